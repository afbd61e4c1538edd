// Motion stage: the skid-steer model. The wheel commands (mean + noise, the
// straight share), the wheel limits (acceleration, braking, speed), and one
// step of the body: v = (v_l + v_r) / 2, omega = (v_r - v_l) / B_eff, the
// heading advanced by the midpoint rule.
#pragma once

#include <cmath>

#include "kernel_config.hpp"
#include "kernel_math.hpp"
#include "kernel_rules.hpp"
#include "lane_block.hpp"

namespace ramp::core::plan_detail {

// The body's speed and turn rate after a step.
struct Twist {
  float v, w;
};

// The wheel speed one step after v towards target: |v| falls by at most the
// braking step, rises (or crosses zero) by at most the acceleration step. With
// equal limits this is clamp(target, v - dv, v + dv).
[[gnu::always_inline]] inline float wheel_step(const KernelConfig& cfg, float v, float target,
                                               float brake_dv) noexcept {
  const float lo =
      v > 0.0f ? fmaxf(v - brake_dv, fminf(0.0f, v - cfg.max_dv_mps)) : v - cfg.max_dv_mps;
  const float hi =
      v < 0.0f ? fminf(v + brake_dv, fmaxf(0.0f, v + cfg.max_dv_mps)) : v + cfg.max_dv_mps;
  return clampf(target, lo, hi);
}

template <int L, bool kNoise, unsigned kRules>
struct MotionStage {
  // Lane i (sample k0 + i) at the start state. With noise, lane 0 follows the
  // mean, lane 1 stops (mean scaled by 0), and the first straight_lanes_of_64
  // lanes of every 64 from k = 2 on are driven straight.
  [[gnu::always_inline]] static void start_lane(const KernelConfig& cfg, const KernelCycle& cyc,
                                                LaneBlock<L>& b, int k0, int i) noexcept {
    MotionLanes<L>& m = b.motion;
    m.x[i] = 0.0f;
    m.y[i] = 0.0f;
    m.c[i] = cyc.start.cos;
    m.s[i] = cyc.start.sin;
    m.yaw[i] = cyc.start.yaw;
    m.vl[i] = cyc.start.v_left;
    m.vr[i] = cyc.start.v_right;
    const int k = k0 + i;
    m.mean_scale[i] = (kNoise && k == 1) ? 0.0f : 1.0f;
    m.straight[i] = (kNoise && k > 1 && (k & 63) < cfg.straight_lanes_of_64) ? 1.0f : 0.0f;
  }

  // Lane i's wheel commands: mean + noise. A straight sample drives both
  // wheels at their mean (its noise is the same on both): straight even where
  // the mean turns, as a slope wants it.
  [[gnu::always_inline]] static Wheels command(const LaneBlock<L>& b, int i, float mean_l,
                                               float mean_r, Wheels noise) noexcept {
    float ul = b.motion.mean_scale[i] * mean_l + noise.left;
    float ur = b.motion.mean_scale[i] * mean_r + noise.right;
    if constexpr ((kRules & kRuleCrest) != 0u) {
      const float both = 0.5f * (ul + ur);
      ul += b.motion.straight[i] * (both - ul);
      ur += b.motion.straight[i] * (both - ur);
    }
    return {ul, ur};
  }

  // The commands through the wheel limits: acceleration and braking (at the
  // state's braking step, HazardLanes::brake_dv), then the speed limit.
  [[gnu::always_inline]] static Wheels limit(const KernelConfig& cfg, const LaneBlock<L>& b, int i,
                                             Wheels u) noexcept {
    const float vl = b.motion.vl[i], vr = b.motion.vr[i];
    float ul = u.left, ur = u.right;
    if constexpr ((kRules & kRuleBraking) != 0u) {
      ul = wheel_step(cfg, vl, ul, b.hazard.brake_dv[i]);
      ur = wheel_step(cfg, vr, ur, b.hazard.brake_dv[i]);
    } else {
      ul = clampf(ul, vl - cfg.max_dv_mps, vl + cfg.max_dv_mps);
      ur = clampf(ur, vr - cfg.max_dv_mps, vr + cfg.max_dv_mps);
    }
    ul = clampf(ul, -cfg.max_wheel_mps, cfg.max_wheel_mps);
    ur = clampf(ur, -cfg.max_wheel_mps, cfg.max_wheel_mps);
    return {ul, ur};
  }

  // Lane i driven one step at the applied wheel speeds u.
  [[gnu::always_inline]] static Twist move(const KernelConfig& cfg, LaneBlock<L>& b, int i,
                                           Wheels u) noexcept {
    MotionLanes<L>& m = b.motion;
    m.vl[i] = u.left;
    m.vr[i] = u.right;
    const float v = 0.5f * (u.left + u.right);
    const float w = (u.right - u.left) * cfg.inv_track_m;
    // Heading: rotate the unit vector by half a step, move, rotate by the other
    // half (midpoint rule). The rotation is small (|omega dt| < 0.4), so short
    // Taylor series replace sin and cos; yaw itself is only summed.
    const float dt = cfg.dt_s;
    const float h = w * (0.5f * dt);
    const float h2 = h * h;
    const float sh = h * (1.0f - h2 * (1.0f / 6.0f) * (1.0f - h2 * (1.0f / 20.0f)));
    const float ch = 1.0f - h2 * 0.5f * (1.0f - h2 * (1.0f / 12.0f) * (1.0f - h2 * (1.0f / 30.0f)));
    const float cm = m.c[i] * ch - m.s[i] * sh;
    const float sm = m.s[i] * ch + m.c[i] * sh;
    m.x[i] += v * dt * cm;
    m.y[i] += v * dt * sm;
    m.c[i] = cm * ch - sm * sh;
    m.s[i] = sm * ch + cm * sh;
    m.yaw[i] += w * dt;
    return {v, w};
  }
};

}  // namespace ramp::core::plan_detail
