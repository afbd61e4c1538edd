// Hazard stage: the hard constraints of each state and the risk rules that
// shape the commands. Per state: the tip / grip bound |v omega|, one packed
// map read (blocked, too steep, the heading cell), the ground under the robot
// at a crest, the heading rules on slopes (docs/planner.md "Risk
// constraints"), the braking limit of the slope, and the corner circles. The
// braking-path probes are the stop-probe stage.
#pragma once

#include <cmath>
#include <cstdint>

#include "corner_circles.hpp"
#include "kernel_config.hpp"
#include "kernel_math.hpp"
#include "kernel_rules.hpp"
#include "lane_block.hpp"
#include "ramp/core/plan/trajectory.hpp"
#include "slope_heading.hpp"
#include "stage_motion.hpp"

namespace ramp::core::plan_detail {

// The start state as the hazard stage judges it.
struct HazardStart {
  std::uint32_t cell;  // under the robot, the ground's slope where unknown
  HeadingOnSlope slope;
  CornerD2 corner;
};

template <int L, unsigned kRules>
struct HazardStage {
  [[gnu::always_inline]] static HazardStart start(const KernelConfig& cfg,
                                                  const KernelCycle& cyc) noexcept {
    const std::uint32_t raw = cell_at(cyc.map, 0.0f, 0.0f);
    const std::uint32_t cell = is_kind(kind_of(raw), CellKind::kUnknown) &&
                                       cyc.ground.reach2 >= 0.0f && cfg.ground_no_pivot == 0
                                   ? (raw & 0xFFFFu) | cyc.ground.heading
                                   : raw;
    const HeadingOnSlope slope = heading_on_slope(
        cyc.start.yaw, 0.5f * (cyc.start.v_left + cyc.start.v_right), cell, cfg.climb_only);
    const CornerD2 corner =
        cfg.corners != 0 ? corner_d2(cfg, cyc.map, 0.0f, 0.0f, cyc.start.cos, cyc.start.sin, true)
                         : CornerD2{0.0f, 0.0f, 0.0f};
    return {cell, slope, corner};
  }

  // The current state is not judged (nothing can change it): no violation.
  [[gnu::always_inline]] static void start_lane(const KernelConfig& cfg, const KernelCycle& cyc,
                                                LaneBlock<L>& b, int i,
                                                const HazardStart& s) noexcept {
    HazardLanes<L>& h = b.hazard;
    h.dev_before[i] = s.slope.dev;
    h.turning_back[i] = s.slope.dev > cfg.heading_limit_rad ? 1 : 0;
    h.slope_lock[i] = slope_locked(cfg, s.slope.rule, s.slope.dev);
    h.corner_before[i] = s.corner.all;
    h.brake_dv[i] = s.slope.descending ? cfg.downhill_brake_dv_mps : cfg.max_brake_dv_mps;
    h.inv_two_decel[i] = s.slope.descending ? cfg.inv_two_decel_downhill : cfg.inv_two_decel;
    h.corner_lead[i] =
        0.5f * (cyc.start.v_left + cyc.start.v_right) < 0.0f ? s.corner.rear : s.corner.front;
    h.violations[i] = 0;
  }

  // The commands of lane i projected onto the slope's side-speed bound where
  // the state locks them (project_side_diff); mean_diff: the mean's v_r - v_l
  // at this step as the lane scales the mean.
  [[gnu::always_inline]] static Wheels project(const KernelConfig& cfg, const LaneBlock<L>& b,
                                               int i, float mean_diff, Wheels u) noexcept {
    project_side_diff(cfg, b.hazard.slope_lock[i], mean_diff, u.left, u.right);
    return u;
  }

  // Lane i's new state, reached at the applied wheel speeds u with twist tw:
  // its constraints, and the slope's braking limit and heading memory for the
  // next step. Returns the cell's kind (the objective's unknown states).
  [[gnu::always_inline]] static std::uint32_t judge(const KernelConfig& cfg, const KernelCycle& cyc,
                                                    LaneBlock<L>& b, int i, Wheels u,
                                                    Twist tw) noexcept {
    HazardLanes<L>& h = b.hazard;
    const float x = b.motion.x[i], y = b.motion.y[i];
    // Tip: v^2 / R = |v omega|.
    std::uint32_t viol = fabsf(tw.v * tw.w) > cfg.tip_limit ? kViolationTip : 0u;
    // One packed map read.
    const std::uint32_t raw = cell_at(cyc.map, x, y);
    const std::uint32_t kind = kind_of(raw);
    std::uint32_t cell = raw;
    if constexpr ((kRules & kRuleCrest) != 0u) {
      // Unknown ground near the robot: the slope it stands on (ground.heading).
      const bool near_ground =
          is_kind(kind, CellKind::kUnknown) && x * x + y * y <= cyc.ground.reach2;
      cell = near_ground && cfg.ground_no_pivot == 0 ? (raw & 0xFFFFu) | cyc.ground.heading : raw;
      const bool pivot =
          u.left * u.right < 0.0f && fabsf(u.right - u.left) > cfg.slope_side_diff_mps;
      viol |= (near_ground && cfg.ground_no_pivot != 0 && pivot) ? kViolationHeading : 0u;
    }
    viol |= is_kind(kind, CellKind::kBlocked) ? kViolationBlocked : 0u;
    viol |= is_kind(kind, CellKind::kTooSteep) ? kViolationTooSteep : 0u;
    // Turning on the slope: heading off the ascent, or the sides apart. A
    // state outside the band that is turning back into it (its deviation
    // smaller than the state before's) is not: when the ground has yawed the
    // robot out of the band, every rollout would otherwise break the
    // constraint at state 1 and the robot would stand on the slope for good.
    // Nor is a state that goes on closing on the ascent once back inside:
    // otherwise the turn back had to end with the sides together on the very
    // step it re-entered the band, which almost no sample does, and a robot
    // standing outside the band stood there for good (docs/planner.md).
    const HeadingOnSlope on_slope = heading_on_slope(b.motion.yaw[i], tw.v, cell, cfg.climb_only);
    if constexpr ((kRules & kRuleBraking) != 0u) {
      h.brake_dv[i] = on_slope.descending ? cfg.downhill_brake_dv_mps : cfg.max_brake_dv_mps;
      h.inv_two_decel[i] = on_slope.descending ? cfg.inv_two_decel_downhill : cfg.inv_two_decel;
    }
    const float dev = on_slope.dev;
    const bool outside = dev > cfg.heading_limit_rad;
    const std::int32_t closing = dev < h.dev_before[i] ? 1 : 0;
    h.turning_back[i] = (outside ? 1 : h.turning_back[i]) & closing;
    const bool recovering = h.turning_back[i] != 0;
    h.dev_before[i] = dev;
    h.slope_lock[i] = slope_locked(cfg, on_slope.rule, dev);
    const bool turning =
        (outside || fabsf(u.right - u.left) > cfg.slope_side_diff_mps) && !recovering;
    viol |= (on_slope.rule && turning && cfg.heading_rules != 0) ? kViolationHeading : 0u;
    h.violations[i] |= viol;
    return kind;
  }

  // The corner circles (the wheels' sweep when turning) of every lane: a lane
  // loop of its own behind a uniform test, so a centre-disc footprint pays
  // nothing.
  [[gnu::always_inline]] static void corners(const KernelConfig& cfg, const KernelCycle& cyc,
                                             LaneBlock<L>& b) noexcept {
    if (cfg.corners == 0) return;
    const MotionLanes<L>& m = b.motion;
    HazardLanes<L>& h = b.hazard;
    RAMP_STEP_LOOP
    for (int i = 0; i < L; ++i) {
      const CornerD2 d = corner_d2(cfg, cyc.map, m.x[i], m.y[i], m.c[i], m.s[i], true);
      h.violations[i] |=
          corner_closing(cyc.map, d.all, h.corner_before[i]) ? kViolationBlocked : 0u;
      h.corner_before[i] = d.all;
      h.corner_lead[i] = m.vl[i] + m.vr[i] < 0.0f ? d.rear : d.front;
    }
  }
};

}  // namespace ramp::core::plan_detail
