// The fused rollout: noise, skid-steer dynamics, one packed map read, the risk
// constraints and the cost, one step at a time for a block of L samples.
// The state of the block lives in small lane arrays (structure of arrays), so
// each statement of the step is one loop over lanes that clang turns into
// AVX-512 / NEON code, the map read into a gather. Nothing is stored per step
// except the applied wheel speeds, which the MPPI update needs.
//
// One template serves the K-sample rollouts (L = 64, with noise) and the
// evaluation of a single sequence (L = 1, no noise), so the returned
// trajectory is costed by exactly the code that ranked the samples.
#pragma once

#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>

#include "philox.hpp"
#include "ramp/core/plan/planner_map.hpp"
#include "ramp/core/plan/planner_params.hpp"
#include "ramp/core/plan/trajectory.hpp"

namespace ramp::core::plan_detail {

// The lane loops touch only lane arrays, the read-only map and the per-step
// slices of the stored controls, which never overlap: tell the vectoriser so
// (otherwise clang gives up on "cannot identify array bounds" for the gather).
#if defined(__clang__)
#define RAMP_LANE_LOOP _Pragma("clang loop vectorize(assume_safety)")
#elif defined(__GNUC__)
#define RAMP_LANE_LOOP _Pragma("GCC ivdep")
#else
#define RAMP_LANE_LOOP
#endif

inline constexpr float kPif = std::numbers::pi_v<float>;
inline constexpr float kInfCost = INFINITY;
inline constexpr std::uint32_t kNoiseStream = 0x52414D50u;  // "RAMP": fourth counter word

// t (linear + squared t): gamma t^2 with {0, gamma}, gamma t with {gamma, 0}.
struct TimePrice {
  float linear = 0.0f, squared = 0.0f;
};

// Everything one iteration's rollouts read. Positions are relative to the
// start state, in float; map coordinates are padded-grid cell units.
struct KernelInput {
  int steps = 0;
  int samples = 0;  // K: stride of the stored controls
  float dt_s = 0.05f;
  float max_wheel_mps = 5.0f;
  float max_dv_mps = 0.2f;  // wheel acceleration limit * dt
  // Braking: |v| falls by at most this a step, and stops in v^2 * inv_two_decel.
  // Driving down a heading cell (a slope of xi_min or more) the drives also
  // hold the body against gravity: there the downhill limit applies
  // (docs/planner.md "Braking").
  float max_brake_dv_mps = 0.2f;          // wheel deceleration limit * dt
  float inv_two_decel = 0.125f;           // 1 / (2 * wheel deceleration limit)
  float downhill_brake_dv_mps = 0.2f;     // downhill deceleration limit * dt
  float inv_two_decel_downhill = 0.125f;  // 1 / (2 * downhill deceleration limit)
  float stop_reaction_s = 0.0f;           // braking starts this long after the probed state
  float inv_track_m = 1.0f;               // 1 / B_eff
  float noise_std_mps = 0.0f;
  int noise_knot_steps = 1;  // noise drawn every this many steps, linear in between
  const std::uint32_t* cells = nullptr;
  int stride = 0;
  float col0 = 0.0f, row0 = 0.0f;  // padded cell coordinates of the start
  float inv_res = 1.0f;
  float col_max = 0.0f, row_max = 0.0f;
  // Corner circles (off: corners = 0): centres at (+-corner_x, +-corner_y) in
  // the body frame; blocked when the cell's squared distance to a blocked cell
  // (cells^2, PlannerMap bits 3-14) is at most corner_d2_max.
  std::int32_t corners = 0;
  float corner_x_m = 0.0f, corner_y_m = 0.0f;
  float corner_d2_max = -1.0f;
  // Braking into the sensor's shadow (off: unknown_stop_m = 0): at most this far.
  float unknown_stop_m = 0.0f;
  std::int32_t stop_checks = 1;           // 0: no braking-path probes (default MPPI)
  std::int32_t straight_lanes_of_64 = 0;  // samples k with k % 64 below this are driven straight
  // The ground under the robot: unknown cells within sqrt(ground_reach2) of the
  // start read as heading cells with this code (heading bit and ascent yaw), or
  // with ground_no_pivot forbid only a pivot. Off: ground_reach2 < 0.
  std::uint32_t ground_heading = 0;
  float ground_reach2 = -1.0f;
  std::int32_t ground_no_pivot = 0;
  float goal_x = 0.0f, goal_y = 0.0f;  // relative to the start
  float goal_r2 = 1.0f;
  float inv_s2 = 1.0f;  // 1 / s_default^2
  float inv_s = 1.0f;   // 1 / s_default
  // The reading of equation (1), as uniform selectors (branch-free lanes):
  std::int32_t phi_time_to_go = 0;  // phi = d / s_default instead of (d / s_default)^2
  std::int32_t cut_at_ttr = 0;      // third term's denominator counts unknown time up to TTR only
  float speed_linear = 1.0f;        // unknown speed cost = |v| (linear + quadratic |v| / v_max)
  float speed_quadratic = 0.0f;     // 1 / v_max for the squared reading, else 0
  float known_only_first_term = 0.0f;  // 1: m = 0 pays (1 - beta) (gamma TTR^2 + phi(x_TTR))
  float max_unknown_steps = 0.0f;      // > 0: the third term's denominator is capped at this
  std::int32_t ttr_known_only = 0;     // 1: the goal is reached only before any unknown state
  float alpha = 0.0f, beta = 1.0f;
  // Price of a time: gamma t^2 as printed, or gamma t. One for the known
  // stretches t_i - t'_{i-1} of the first term (and m = 0's [0, TTR]), one for
  // TTR in the second term and the min-time baseline.
  TimePrice stretch_price, ttr_price;
  float tip_limit = INFINITY;  // |v omega| bound (grip, tip): +inf when neither applies
  float heading_limit_rad = 0.0f;
  std::int32_t heading_rules = 0;        // the heading rules on slope cells (risk constraints)
  float slope_side_diff_mps = INFINITY;  // |v_r - v_l| bound where xi >= xi_min (+inf: off)
  // RiskParams::slope_turn_sampling project: the commands of a state where
  // the heading rules hold, inside the band, take the mean's side difference
  // clamped to slope_side_diff_mps (0: reject, the bound is a state
  // constraint only).
  std::int32_t project_slope_turn = 0;
  // RiskParams::heading_rule climb: the heading rules hold only where the
  // heading climbs at least xi_min (PlannerMap's climbing deviation).
  std::int32_t climb_only = 0;
  float yaw0 = 0.0f, cos0 = 1.0f, sin0 = 0.0f;
  float v_left0 = 0.0f, v_right0 = 0.0f;
  std::uint32_t key0 = 0, key1 = 0, iteration = 0;
  const float* mean_left = nullptr;  // steps values
  const float* mean_right = nullptr;
};

// Optional per-state output of an L = 1 run (steps + 1 values each).
struct Recorder {
  float* x = nullptr;
  float* y = nullptr;
  float* yaw = nullptr;
  float* v_left = nullptr;
  float* v_right = nullptr;
};

inline float clampf(float v, float lo, float hi) noexcept { return fminf(fmaxf(v, lo), hi); }

// sqrt(d2) for d2 >= 0 without the library call: sqrtf may set errno, so clang
// will not vectorise a lane loop that calls it (the kernel ran 5x slower).
// Bit-trick reciprocal square root plus three Newton steps: to float rounding
// (relative error < 2e-7 for d2 in [1e-30, 1e30]); d2 = 0 gives ~1e-15.
inline float sqrt_nonneg(float d2) noexcept {
  const float x = fmaxf(d2, 1e-30f);
  float y = std::bit_cast<float>(0x5F3759DFu - (std::bit_cast<std::uint32_t>(x) >> 1));
  for (int k = 0; k < 3; ++k) y *= 1.5f - 0.5f * x * y * y;
  return x * y;
}

// Cost-to-go phi from the squared goal distance d2, per the reading.
inline float phi_of(const KernelInput& in, float d2) noexcept {
  const float time_to_go = sqrt_nonneg(d2) * in.inv_s;
  const float squared = d2 * in.inv_s2;
  return in.phi_time_to_go ? time_to_go : squared;
}

inline float time_price(const TimePrice& p, float t_s) noexcept {
  return t_s * (p.linear + p.squared * t_s);
}

// What one unknown state's speed adds to the third term's numerator.
inline float unknown_speed_cost(const KernelInput& in, float v) noexcept {
  const float a = fabsf(v);
  return a * (in.speed_linear + in.speed_quadratic * a);
}

// The heading yaw against a heading cell's ascent yaw a: theta = min(|yaw - a|,
// |yaw - pi - a|) folded, the distance of the heading to the nearest multiple
// of pi from a (0 off slope cells; only the risk constraints read it); and
// whether a robot moving forward (v >= 0) or backward drives down that slope,
// its direction of travel nearer the descent than the ascent (false off
// heading cells). One floor serves both: the multiple of pi is odd when the
// heading is nearer the descent.
// `rule`: the heading rules apply to this state: a heading cell and, with
// the climb reading (climb_only), a heading that climbs at least xi_min along
// the way (dev below the cell's climbing deviation), not a traverse.
struct HeadingOnSlope {
  float dev;
  bool descending;
  bool rule;
};
inline HeadingOnSlope heading_on_slope(float yaw, float v, std::uint32_t cell,
                                       std::int32_t climb_only) noexcept {
  const float ascent =
      static_cast<float>(static_cast<std::int32_t>(cell >> kCellYawShift)) * kCellYawUnitRad;
  float dev = yaw - ascent;
  const float k = floorf(dev * (1.0f / kPif) + 0.5f);
  dev -= kPif * k;
  const bool slope = (cell & kCellHeadingBit) != 0u;
  const bool facing_down = (static_cast<std::int32_t>(k) & 1) != 0;
  const float climb_dev =
      static_cast<float>(static_cast<std::int32_t>((cell >> kCellClimbShift) & kCellClimbMax)) *
      kCellClimbUnitRad;
  const float a = slope ? fabsf(dev) : 0.0f;
  // & and ==, not && and ?:, keep the lane loop free of branches.
  return {a, static_cast<bool>(slope & (facing_down == (v >= 0.0f))),
          static_cast<bool>(slope & ((climb_only == 0) | (a < climb_dev)))};
}

// Packed cell under a relative position (clamped into the padded grid).
inline std::uint32_t cell_at(const KernelInput& in, float x, float y) noexcept {
  const float fc = clampf(x * in.inv_res + in.col0, 0.0f, in.col_max);
  const float fr = clampf(y * in.inv_res + in.row0, 0.0f, in.row_max);
  return in
      .cells[static_cast<std::ptrdiff_t>(static_cast<int>(fr)) * in.stride + static_cast<int>(fc)];
}

// kViolationNoStop when the straight braking path from (x, y) at speed v along
// (c, s), v t_reaction + v^2 / 2b at the state's braking limit b
// (inv_two_decel = 1 / 2b), probed at four points, meets a blocked or too
// steep cell.
inline std::uint32_t stop_violation(const KernelInput& in, float x, float y, float c, float s,
                                    float v, float inv_two_decel) noexcept {
  const float quarter = (v * fabsf(v) * inv_two_decel + v * in.stop_reaction_s) * 0.25f;
  std::uint32_t viol = 0u;
  for (int q = 1; q <= 4; ++q) {
    const float d = quarter * static_cast<float>(q);
    const std::uint32_t kind = cell_at(in, x + d * c, y + d * s) & kCellKindMask;
    viol |= kind >= static_cast<std::uint32_t>(CellKind::kBlocked) ? kViolationNoStop : 0u;
  }
  return viol;
}

// kViolationNoStop when the braking path from (x, y) at speed v along (c, s)
// ends more than unknown_stop_m inside the sensor's shadow: the point that far
// before its end and the end are both hidden cells (PlannerMap bit 15), so the
// robot could not stop short of what may stand just past a crest. A path
// shorter than unknown_stop_m is never judged: slow enough, the robot may
// drive into the shadow.
inline std::uint32_t unknown_stop_violation(const KernelInput& in, float x, float y, float c,
                                            float s, float v, float inv_two_decel) noexcept {
  const float d = v * fabsf(v) * inv_two_decel + v * in.stop_reaction_s;
  const float back = d - (d < 0.0f ? -in.unknown_stop_m : in.unknown_stop_m);
  const bool far = fabsf(d) > in.unknown_stop_m;
  const std::uint32_t end = cell_at(in, x + d * c, y + d * s);
  const std::uint32_t before = cell_at(in, x + back * c, y + back * s);
  return (far && (end & before & kCellHiddenBit) != 0u) ? kViolationNoStop : 0u;
}

// Squared distance (cells^2) from the cell under a relative position to the
// nearest blocked cell, capped (PlannerMap bits 3-14).
[[gnu::always_inline]] inline float blocked_d2_at(const KernelInput& in, float x,
                                                  float y) noexcept {
  return static_cast<float>((cell_at(in, x, y) >> kCellDistShift) & kCellDistMax);
}

// The corner circles' squared distances (cells^2) to the nearest blocked cell
// for the robot at (x, y) heading (c, s): the front pair's minimum, and with
// all_four the rear pair's and the minimum over all four.
struct CornerD2 {
  float front, rear, all;
};
[[gnu::always_inline]] inline CornerD2 corner_d2(const KernelInput& in, float x, float y, float c,
                                                 float s, bool all_four) noexcept {
  const float fx = in.corner_x_m * c, fy = in.corner_x_m * s;   // forward
  const float lx = -in.corner_y_m * s, ly = in.corner_y_m * c;  // left
  const float front = fminf(blocked_d2_at(in, x + fx + lx, y + fy + ly),
                            blocked_d2_at(in, x + fx - lx, y + fy - ly));
  float rear = front, all = front;
  if (all_four) {
    rear = fminf(blocked_d2_at(in, x - fx + lx, y - fy + ly),
                 blocked_d2_at(in, x - fx - lx, y - fy - ly));
    all = fminf(front, rear);
  }
  return {front, rear, all};
}

// A corner circle reaching a blocked cell (d2 <= corner_d2_max) breaks the
// constraint unless it is no closer than `before`: a robot whose wheels are
// already within the margin (it stopped there, or the body slid) may back or
// turn away, as long as it does not come closer, instead of every rollout
// being blocked from state 1 and the robot standing there for good.
[[gnu::always_inline]] inline bool corner_closing(const KernelInput& in, float d2,
                                                  float before) noexcept {
  return d2 <= in.corner_d2_max && d2 < before;
}

// kViolationNoStop when braking from (x, y) at speed v along (c, s), probed at
// the four points of stop_violation, brings a leading corner within the margin
// and closer than it is now (lead_now: the front pair's distance driving
// forward, the rear pair's backing). Backing, the braking path runs behind the
// robot and the rear wheels lead: seen from the reversed heading they are its
// front pair, so the probes take (-c, -s) and |v|.
[[gnu::always_inline]] inline std::uint32_t stop_corner_violation(const KernelInput& in, float x,
                                                                  float y, float c, float s,
                                                                  float v, float lead_now,
                                                                  float inv_two_decel) noexcept {
  const float sign = v < 0.0f ? -1.0f : 1.0f;
  c *= sign;
  s *= sign;
  v = fabsf(v);
  const float quarter = (v * v * inv_two_decel + v * in.stop_reaction_s) * 0.25f;
  // The four probes written out: a loop here kept clang from vectorising the lanes.
  const float d1 = quarter, d2 = 2.0f * quarter, d3 = 3.0f * quarter, d4 = 4.0f * quarter;
  const float m = fminf(fminf(corner_d2(in, x + d1 * c, y + d1 * s, c, s, false).front,
                              corner_d2(in, x + d2 * c, y + d2 * s, c, s, false).front),
                        fminf(corner_d2(in, x + d3 * c, y + d3 * s, c, s, false).front,
                              corner_d2(in, x + d4 * c, y + d4 * s, c, s, false).front));
  return corner_closing(in, m, lead_now) ? kViolationNoStop : 0u;
}

// States between two braking-path probes along a rollout (0.2 s at 20 Hz).
inline constexpr int kStopProbeSteps = 4;

// Per-lane bookkeeping of equation (1) and of the min-time baseline.
template <int L>
struct CostLanes {
  std::int32_t in_unknown[L];
  std::int32_t reached[L];
  std::int32_t enter_step[L];     // t_i of the open unknown stretch, in steps
  std::int32_t transitions[L];    // m
  std::int32_t unknown_steps[L];  // sum f (t'_i - t_i)
  std::int32_t unknown_ttr[L];    // unknown states with t <= TTR (the cut denominator)
  float last_exit_s[L];           // t'_{i-1}; t'_0 = 0
  float transition_sum[L];        // sum [gamma (t_i - t'_{i-1})^2 + phi(x_{t_i})], t_i <= TTR
  float unknown_speed_sum[L];     // sum |v_t| over unknown states, t <= TTR
  float ttr_s[L];
  float phi_ttr[L];
  std::uint32_t violations[L];
};

// State t of lane i is observed: unknown-space transitions, speed, goal.
template <int L>
inline void observe(const KernelInput& in, CostLanes<L>& c, int i, std::int32_t t, float t_s,
                    std::int32_t unknown, float speed, float d2, float phi) noexcept {
  const std::int32_t before = 1 - c.reached[i];  // t <= TTR
  const std::int32_t enter = unknown & (1 - c.in_unknown[i]);
  const std::int32_t leave = c.in_unknown[i] & (1 - unknown);
  const float since_exit_s = t_s - c.last_exit_s[i];
  c.transitions[i] += enter;
  c.transition_sum[i] += (enter & before) ? time_price(in.stretch_price, since_exit_s) + phi : 0.0f;
  c.unknown_steps[i] += leave ? t - c.enter_step[i] : 0;
  c.enter_step[i] = enter ? t : c.enter_step[i];
  c.last_exit_s[i] = leave ? t_s : c.last_exit_s[i];
  c.unknown_speed_sum[i] += (unknown & before) ? speed : 0.0f;
  c.unknown_ttr[i] += unknown & before;
  c.in_unknown[i] = unknown;
  const std::int32_t via_unknown = in.ttr_known_only & (c.transitions[i] > 0 ? 1 : 0);
  const std::int32_t arrive = before & (d2 <= in.goal_r2 ? 1 : 0) & (1 - via_unknown);
  c.ttr_s[i] = arrive ? t_s : c.ttr_s[i];
  c.phi_ttr[i] = arrive ? phi : c.phi_ttr[i];
  c.reached[i] |= arrive;
}

// Draws the noise of knot j for lanes k0 .. k0 + L - 1.
template <int L>
// `straight`: 1 for the lanes driven straight (rollout_block), which take one
// noise for both wheels: where the sides may not differ (a slope) independent
// noise leaves almost no rollout feasible.
inline void draw_knot(const KernelInput& in, int k0, int j, const float* sigma,
                      const float* straight, float* left, float* right) noexcept {
  RAMP_LANE_LOOP
  for (int i = 0; i < L; ++i) {
    std::uint32_t r0 = static_cast<std::uint32_t>(k0 + i), r1 = static_cast<std::uint32_t>(j);
    std::uint32_t r2 = in.iteration, r3 = kNoiseStream;
    philox4x32_10(r0, r1, r2, r3, in.key0, in.key1);
    left[i] = sigma[i] * irwin_hall4(r0, r1);
    right[i] = straight[i] != 0.0f ? left[i] : sigma[i] * irwin_hall4(r2, r3);
  }
}

// The wheel speed one step after v towards target: |v| falls by at most the
// braking step, rises (or crosses zero) by at most the acceleration step. With
// equal limits this is clamp(target, v - dv, v + dv).
inline float wheel_step(const KernelInput& in, float v, float target, float brake_dv) noexcept {
  const float lo =
      v > 0.0f ? fmaxf(v - brake_dv, fminf(0.0f, v - in.max_dv_mps)) : v - in.max_dv_mps;
  const float hi =
      v < 0.0f ? fminf(v + brake_dv, fmaxf(0.0f, v + in.max_dv_mps)) : v + in.max_dv_mps;
  return clampf(target, lo, hi);
}

// 1 when the commands of a state whose heading rules apply (`rule`:
// heading_on_slope) with heading deviation dev are projected onto the
// side-speed bound (inside the band, the rules on and projection chosen),
// else 0. Outside the band the robot may turn back freely as long as it
// closes on the band (rollout_block).
inline float slope_locked(const KernelInput& in, bool rule, float dev) noexcept {
  const bool lock =
      rule && dev <= in.heading_limit_rad && in.heading_rules != 0 && in.project_slope_turn != 0;
  return lock ? 1.0f : 0.0f;
}

// The wheel commands (ul, ur) moved, where lock is 1, to the pair with the
// same mean speed and the sides apart by the mean sequence's own difference
// (mean_diff: the mean's v_r - v_l at this step, scaled as the sample scales
// the mean), clamped to slope_side_diff_mps. The noise keeps perturbing the
// speed but not the turn: clamping each sample's own difference instead left
// most samples (their difference noise ~1.1 m/s against a 0.2 bound) turning
// at the bound one way or the other, and a robot restarting on hill30's slope
// turned 34 deg off the ascent in 4 s. Before the wheel limits: they move each
// side towards its command by a clamp that is monotone and 1-Lipschitz, so
// from sides already within the bound the applied pair stays within it (to
// the braking rule's per-side difference).
inline void project_side_diff(const KernelInput& in, float lock, float mean_diff, float& ul,
                              float& ur) noexcept {
  const float mid = 0.5f * (ul + ur);
  // A hair inside the bound: mid +- half rounds, and the state check
  // (|ur - ul| > bound) must not fail on the rounding.
  const float half_bound = 0.49995f * in.slope_side_diff_mps;
  const float half = clampf(0.5f * mean_diff, -half_bound, half_bound);
  ul += lock * ((mid - half) - ul);
  ur += lock * ((mid + half) - ur);
}

// The optional rules rollout_block compiles in (kRules), picked once per
// batch from the input: without them their per-step arithmetic is compiled
// out. kRuleCrest: the straight share or the ground under the robot (about
// 10% of a step); kRuleBraking: braking limits other than the acceleration
// limit (about 20%).
inline constexpr unsigned kRuleCrest = 1u, kRuleBraking = 2u;
inline unsigned kernel_rules(const KernelInput& in) noexcept {
  const bool crest = in.straight_lanes_of_64 > 0 || in.ground_reach2 >= 0.0f;
  // The braking distances follow from the same limits as the steps.
  const bool braking =
      in.max_brake_dv_mps != in.max_dv_mps || in.downhill_brake_dv_mps != in.max_brake_dv_mps;
  return (crest ? kRuleCrest : 0u) | (braking ? kRuleBraking : 0u);
}

// Runs lanes k0 .. k0 + L - 1. kNoise: add noise (lane k = 0 is the mean
// itself, k = 1 a full stop); otherwise follow the mean exactly. The noise is
// drawn at knots every noise_knot_steps and interpolated linearly: smooth
// perturbations explore speeds the acceleration limit would flatten out of
// white noise, and cost a generator call per knot instead of per step.
// kStore: write the applied wheel speeds to store_*[t * samples + k] and each
// sample's violated constraints (kViolation* bits) to violations_out[k].
// kRules: the optional rules compiled in (kernel_rules()).
template <CostKind kCost, int L, bool kNoise, bool kStore, unsigned kRules = 0u>
void rollout_block(const KernelInput& in, int k0, float* __restrict cost_out,
                   float* __restrict store_left, float* __restrict store_right,
                   std::uint32_t* __restrict violations_out, RolloutCost* detail,
                   const Recorder* rec) noexcept {
  float x[L], y[L], c[L], s[L], yaw[L], vl[L], vr[L], sigma[L], mean_scale[L], straight[L];
  float dev_before[L];           // |heading deviation| of the state before, 0 off heading cells
  float slope_lock[L];           // 1: the heading rules hold at this state, inside the band
  std::int32_t turning_back[L];  // 1 from a state outside the heading band while closing on it
  float corner_before[L];        // the state before's corner distance (all four), cells^2
  float corner_lead[L];          // this state's leading corners' distance, for the braking path
  float brake_dv[L];             // this state's braking step: down a slope, the downhill one
  float inv_two_decel[L];        // ... and its braking distance's 1 / 2b
  [[maybe_unused]] float knot_l0[L], knot_l1[L], knot_r0[L], knot_r1[L];
  CostLanes<L> cl;
  const std::uint32_t start_raw = cell_at(in, 0.0f, 0.0f);
  const std::uint32_t start_cell =
      (start_raw & kCellKindMask) == static_cast<std::uint32_t>(CellKind::kUnknown) &&
              in.ground_reach2 >= 0.0f && in.ground_no_pivot == 0
          ? (start_raw & 0xFFFFu) | in.ground_heading
          : start_raw;
  const std::int32_t start_unknown =
      (start_cell & kCellKindMask) == static_cast<std::uint32_t>(CellKind::kUnknown) ? 1 : 0;
  const HeadingOnSlope start_slope =
      heading_on_slope(in.yaw0, 0.5f * (in.v_left0 + in.v_right0), start_cell, in.climb_only);
  const float start_dev = start_slope.dev;
  const bool start_down = start_slope.descending;
  const float start_d2 = in.goal_x * in.goal_x + in.goal_y * in.goal_y;
  const float start_speed = unknown_speed_cost(in, 0.5f * (in.v_left0 + in.v_right0));
  const float start_phi = phi_of(in, start_d2);
  const CornerD2 start_corner = in.corners != 0 ? corner_d2(in, 0.0f, 0.0f, in.cos0, in.sin0, true)
                                                : CornerD2{0.0f, 0.0f, 0.0f};
  for (int i = 0; i < L; ++i) {
    x[i] = 0.0f;
    y[i] = 0.0f;
    c[i] = in.cos0;
    s[i] = in.sin0;
    yaw[i] = in.yaw0;
    dev_before[i] = start_dev;
    turning_back[i] = start_dev > in.heading_limit_rad ? 1 : 0;
    slope_lock[i] = slope_locked(in, start_slope.rule, start_dev);
    corner_before[i] = start_corner.all;
    brake_dv[i] = start_down ? in.downhill_brake_dv_mps : in.max_brake_dv_mps;
    inv_two_decel[i] = start_down ? in.inv_two_decel_downhill : in.inv_two_decel;
    corner_lead[i] =
        0.5f * (in.v_left0 + in.v_right0) < 0.0f ? start_corner.rear : start_corner.front;
    vl[i] = in.v_left0;
    vr[i] = in.v_right0;
    const int k = k0 + i;
    sigma[i] = (kNoise && k > 1) ? in.noise_std_mps : 0.0f;
    mean_scale[i] = (kNoise && k == 1) ? 0.0f : 1.0f;
    straight[i] = (kNoise && k > 1 && (k & 63) < in.straight_lanes_of_64) ? 1.0f : 0.0f;
    cl.in_unknown[i] = 0;  // the robot comes from known space: starting in unknown is t_1 = 0
    cl.reached[i] = 0;
    cl.enter_step[i] = 0;
    cl.transitions[i] = 0;
    cl.unknown_steps[i] = 0;
    cl.unknown_ttr[i] = 0;
    cl.last_exit_s[i] = 0.0f;
    cl.transition_sum[i] = 0.0f;
    cl.unknown_speed_sum[i] = 0.0f;
    cl.ttr_s[i] = 0.0f;
    cl.phi_ttr[i] = 0.0f;
    cl.violations[i] = 0;  // the current state is not judged: nothing can change it
    if constexpr (kCost == CostKind::kRamp) {
      observe(in, cl, i, 0, 0.0f, start_unknown, start_speed, start_d2, start_phi);
    } else {
      cl.reached[i] = start_d2 <= in.goal_r2 ? 1 : 0;
    }
  }
  if constexpr (L == 1) {
    if (rec != nullptr) {
      rec->x[0] = 0.0f;
      rec->y[0] = 0.0f;
      rec->yaw[0] = in.yaw0;
      rec->v_left[0] = in.v_left0;
      rec->v_right[0] = in.v_right0;
    }
  }

  const int knot = in.noise_knot_steps;
  const float inv_knot = 1.0f / static_cast<float>(knot);
  if constexpr (kNoise) {
    draw_knot<L>(in, k0, 0, sigma, straight, knot_l0, knot_r0);
    draw_knot<L>(in, k0, 1, sigma, straight, knot_l1, knot_r1);
  }
  const float dt = in.dt_s;
  const float half_dt = 0.5f * dt;
  for (int t = 0; t < in.steps; ++t) {
    const float mean_l = in.mean_left[t];
    const float mean_r = in.mean_right[t];
    [[maybe_unused]] float frac = 0.0f;
    if constexpr (kNoise) {
      const int phase = t % knot;
      if (phase == 0 && t > 0) {
        for (int i = 0; i < L; ++i) {
          knot_l0[i] = knot_l1[i];
          knot_r0[i] = knot_r1[i];
        }
        draw_knot<L>(in, k0, t / knot + 1, sigma, straight, knot_l1, knot_r1);
      }
      frac = static_cast<float>(phase) * inv_knot;
    }
    const std::int32_t state_t = t + 1;
    const float t_s = static_cast<float>(state_t) * dt;
    [[maybe_unused]] float* const out_l =
        kStore ? store_left + static_cast<std::ptrdiff_t>(t) * in.samples + k0 : nullptr;
    [[maybe_unused]] float* const out_r =
        kStore ? store_right + static_cast<std::ptrdiff_t>(t) * in.samples + k0 : nullptr;
    RAMP_LANE_LOOP
    for (int i = 0; i < L; ++i) {
      float noise_l = 0.0f, noise_r = 0.0f;
      if constexpr (kNoise) {
        noise_l = knot_l0[i] + frac * (knot_l1[i] - knot_l0[i]);
        noise_r = knot_r0[i] + frac * (knot_r1[i] - knot_r0[i]);
      }
      // Wheel commands: mean + noise, then the acceleration and speed limits.
      float ul = mean_scale[i] * mean_l + noise_l;
      float ur = mean_scale[i] * mean_r + noise_r;
      // A straight sample drives both wheels at their mean (its noise is the same
      // on both): straight even where the mean turns, as a slope wants it.
      if constexpr ((kRules & kRuleCrest) != 0u) {
        const float both = 0.5f * (ul + ur);
        ul += straight[i] * (both - ul);
        ur += straight[i] * (both - ur);
      }
      project_side_diff(in, slope_lock[i], mean_scale[i] * (mean_r - mean_l), ul, ur);
      if constexpr ((kRules & kRuleBraking) != 0u) {
        ul = wheel_step(in, vl[i], ul, brake_dv[i]);
        ur = wheel_step(in, vr[i], ur, brake_dv[i]);
      } else {
        ul = clampf(ul, vl[i] - in.max_dv_mps, vl[i] + in.max_dv_mps);
        ur = clampf(ur, vr[i] - in.max_dv_mps, vr[i] + in.max_dv_mps);
      }
      ul = clampf(ul, -in.max_wheel_mps, in.max_wheel_mps);
      ur = clampf(ur, -in.max_wheel_mps, in.max_wheel_mps);
      if constexpr (kStore) {
        out_l[i] = ul;
        out_r[i] = ur;
      }
      vl[i] = ul;
      vr[i] = ur;
      const float v = 0.5f * (ul + ur);
      const float w = (ur - ul) * in.inv_track_m;
      // Tip: v^2 / R = |v omega|.
      std::uint32_t viol = fabsf(v * w) > in.tip_limit ? kViolationTip : 0u;

      // Heading: rotate the unit vector by half a step, move, rotate by the other
      // half (midpoint rule). The rotation is small (|omega dt| < 0.4), so short
      // Taylor series replace sin and cos; yaw itself is only summed.
      const float h = w * half_dt;
      const float h2 = h * h;
      const float sh = h * (1.0f - h2 * (1.0f / 6.0f) * (1.0f - h2 * (1.0f / 20.0f)));
      const float ch =
          1.0f - h2 * 0.5f * (1.0f - h2 * (1.0f / 12.0f) * (1.0f - h2 * (1.0f / 30.0f)));
      const float cm = c[i] * ch - s[i] * sh;
      const float sm = s[i] * ch + c[i] * sh;
      x[i] += v * dt * cm;
      y[i] += v * dt * sm;
      c[i] = cm * ch - sm * sh;
      s[i] = sm * ch + cm * sh;
      yaw[i] += w * dt;

      // One packed map read.
      const std::uint32_t raw = cell_at(in, x[i], y[i]);
      const std::uint32_t kind = raw & kCellKindMask;
      std::uint32_t cell = raw;
      if constexpr ((kRules & kRuleCrest) != 0u) {
        // Unknown ground near the robot: the slope it stands on (ground_heading).
        const bool near_ground = kind == static_cast<std::uint32_t>(CellKind::kUnknown) &&
                                 x[i] * x[i] + y[i] * y[i] <= in.ground_reach2;
        cell = near_ground && in.ground_no_pivot == 0 ? (raw & 0xFFFFu) | in.ground_heading : raw;
        const bool pivot = ul * ur < 0.0f && fabsf(ur - ul) > in.slope_side_diff_mps;
        viol |= (near_ground && in.ground_no_pivot != 0 && pivot) ? kViolationHeading : 0u;
      }
      viol |= kind == static_cast<std::uint32_t>(CellKind::kBlocked) ? kViolationBlocked : 0u;
      viol |= kind == static_cast<std::uint32_t>(CellKind::kTooSteep) ? kViolationTooSteep : 0u;
      // Turning on the slope: heading off the ascent, or the sides apart. A
      // state outside the band that is turning back into it (its deviation
      // smaller than the state before's) is not: when the ground has yawed the
      // robot out of the band, every rollout would otherwise break the
      // constraint at state 1 and the robot would stand on the slope for good.
      // Nor is a state that goes on closing on the ascent once back inside:
      // otherwise the turn back had to end with the sides together on the very
      // step it re-entered the band, which almost no sample does, and a robot
      // standing outside the band stood there for good (docs/planner.md).
      const HeadingOnSlope on_slope = heading_on_slope(yaw[i], v, cell, in.climb_only);
      if constexpr ((kRules & kRuleBraking) != 0u) {
        brake_dv[i] = on_slope.descending ? in.downhill_brake_dv_mps : in.max_brake_dv_mps;
        inv_two_decel[i] = on_slope.descending ? in.inv_two_decel_downhill : in.inv_two_decel;
      }
      const float dev = on_slope.dev;
      const bool outside = dev > in.heading_limit_rad;
      const std::int32_t closing = dev < dev_before[i] ? 1 : 0;
      turning_back[i] = (outside ? 1 : turning_back[i]) & closing;
      const bool recovering = turning_back[i] != 0;
      dev_before[i] = dev;
      slope_lock[i] = slope_locked(in, on_slope.rule, dev);
      const bool turning = (outside || fabsf(ur - ul) > in.slope_side_diff_mps) && !recovering;
      viol |= (on_slope.rule && turning && in.heading_rules != 0) ? kViolationHeading : 0u;
      cl.violations[i] |= viol;

      const float dx = in.goal_x - x[i];
      const float dy = in.goal_y - y[i];
      const float d2 = dx * dx + dy * dy;
      if constexpr (kCost == CostKind::kRamp) {
        const std::int32_t unknown = kind == static_cast<std::uint32_t>(CellKind::kUnknown) ? 1 : 0;
        observe(in, cl, i, state_t, t_s, unknown, unknown_speed_cost(in, v), d2, phi_of(in, d2));
      } else {
        const std::int32_t arrive = (1 - cl.reached[i]) & (d2 <= in.goal_r2 ? 1 : 0);
        cl.ttr_s[i] = arrive ? t_s : cl.ttr_s[i];
        cl.reached[i] |= arrive;
      }
    }
    // The corner circles (the wheels' sweep when turning): a lane loop of its
    // own behind a uniform test, so a centre-disc footprint pays nothing.
    if (in.corners != 0) {
      RAMP_LANE_LOOP
      for (int i = 0; i < L; ++i) {
        const CornerD2 d = corner_d2(in, x[i], y[i], c[i], s[i], true);
        cl.violations[i] |= corner_closing(in, d.all, corner_before[i]) ? kViolationBlocked : 0u;
        corner_before[i] = d.all;
        corner_lead[i] = vl[i] + vr[i] < 0.0f ? d.rear : d.front;
      }
    }
    // Every few states the robot must still be able to brake to a stop short
    // of what the map shows blocked: a rock seen late (its near face turning
    // occupied cycle after cycle) is then passed slowly enough to stop. Its own
    // lane loop, so the step loop above stays branch-free.
    if (in.stop_checks != 0 && t % kStopProbeSteps == kStopProbeSteps - 1) {
      RAMP_LANE_LOOP
      for (int i = 0; i < L; ++i) {
        cl.violations[i] |=
            stop_violation(in, x[i], y[i], c[i], s[i], 0.5f * (vl[i] + vr[i]), inv_two_decel[i]);
      }
      if (in.corners != 0) {
        RAMP_LANE_LOOP
        for (int i = 0; i < L; ++i) {
          cl.violations[i] |= stop_corner_violation(
              in, x[i], y[i], c[i], s[i], 0.5f * (vl[i] + vr[i]), corner_lead[i], inv_two_decel[i]);
        }
      }
      if (in.unknown_stop_m > 0.0f) {
        RAMP_LANE_LOOP
        for (int i = 0; i < L; ++i) {
          cl.violations[i] |= unknown_stop_violation(in, x[i], y[i], c[i], s[i],
                                                     0.5f * (vl[i] + vr[i]), inv_two_decel[i]);
        }
      }
    }
    if constexpr (L == 1) {
      if (rec != nullptr) {
        rec->x[state_t] = x[0];
        rec->y[state_t] = y[0];
        rec->yaw[state_t] = yaw[0];
        rec->v_left[state_t] = vl[0];
        rec->v_right[state_t] = vr[0];
      }
    }
  }

  // The horizon ends somewhere: require that the robot could still stop from
  // there. The straight braking path (v^2 / 2a at the wheel acceleration
  // limit) is probed at four points; a blocked or too steep cell on it makes
  // the rollout infeasible, so no plan ends at speed in front of a wall.
  if (in.stop_checks != 0) {
    RAMP_LANE_LOOP
    for (int i = 0; i < L; ++i) {
      cl.violations[i] |=
          stop_violation(in, x[i], y[i], c[i], s[i], 0.5f * (vl[i] + vr[i]), inv_two_decel[i]);
    }
    if (in.corners != 0) {
      RAMP_LANE_LOOP
      for (int i = 0; i < L; ++i) {
        cl.violations[i] |= stop_corner_violation(
            in, x[i], y[i], c[i], s[i], 0.5f * (vl[i] + vr[i]), corner_lead[i], inv_two_decel[i]);
      }
    }
    if (in.unknown_stop_m > 0.0f) {
      RAMP_LANE_LOOP
      for (int i = 0; i < L; ++i) {
        cl.violations[i] |= unknown_stop_violation(in, x[i], y[i], c[i], s[i],
                                                   0.5f * (vl[i] + vr[i]), inv_two_decel[i]);
      }
    }
  }

  const float horizon_s = static_cast<float>(in.steps) * dt;
  for (int i = 0; i < L; ++i) {
    const float dx = in.goal_x - x[i];
    const float dy = in.goal_y - y[i];
    const float phi_end = phi_of(in, dx * dx + dy * dy);
    const float ttr = cl.reached[i] ? cl.ttr_s[i] : horizon_s;
    float first = 0.0f, second = 0.0f, third = 0.0f;
    if constexpr (kCost == CostKind::kRamp) {
      // An unknown stretch still open at T closes at t'_m = T.
      const std::int32_t all_unknown_steps =
          cl.unknown_steps[i] + (cl.in_unknown[i] ? in.steps - cl.enter_step[i] : 0);
      // Cut at TTR, the ratio is the mean over exactly the states it sums.
      const std::int32_t unknown_steps = in.cut_at_ttr ? cl.unknown_ttr[i] : all_unknown_steps;
      const float phi_ttr = cl.reached[i] ? cl.phi_ttr[i] : phi_end;
      first = cl.transitions[i] > 0
                  ? (1.0f - in.beta) * cl.transition_sum[i] / static_cast<float>(cl.transitions[i])
                  : in.known_only_first_term * (1.0f - in.beta) *
                        (time_price(in.stretch_price, ttr) + phi_ttr);
      second = in.beta * (time_price(in.ttr_price, ttr) + phi_ttr);
      const float steps_f = static_cast<float>(unknown_steps);
      const float denominator =
          in.max_unknown_steps > 0.0f ? fminf(steps_f, in.max_unknown_steps) : steps_f;
      third = unknown_steps > 0 ? in.alpha * cl.unknown_speed_sum[i] / denominator : 0.0f;
    } else {
      // Fixed horizon: time to reach plus the cost-to-go from the end of the horizon.
      second = time_price(in.ttr_price, ttr) + phi_end;
    }
    const float total = first + second + third;
    cost_out[i] = cl.violations[i] == 0u ? total : kInfCost;
    if constexpr (kStore) violations_out[k0 + i] = cl.violations[i];
    if constexpr (L == 1) {
      if (detail != nullptr) {
        detail->total = cost_out[i];
        detail->transition_term = first;
        detail->time_to_reach_term = second;
        detail->unknown_speed_term = third;
        detail->transitions = cl.transitions[i];
        detail->time_to_reach_s = ttr;
        detail->reaches_goal = cl.reached[i] != 0;
        detail->violations = cl.violations[i];
      }
    }
  }
}

}  // namespace ramp::core::plan_detail
