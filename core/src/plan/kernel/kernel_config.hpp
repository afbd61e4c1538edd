// What the rollout kernel reads, in two parts: KernelConfig, fixed when the
// planner is built (limits, footprint, rules, objective weights), and
// KernelCycle, set each planning cycle (the map view, the start, the goal,
// the mean sequence). Positions are relative to the start state, in float;
// map coordinates are padded-grid cell units.
#pragma once

#include <cmath>
#include <cstdint>

namespace ramp::core::plan_detail {

// t (linear + squared t): gamma t^2 with {0, gamma}, gamma t with {gamma, 0}.
struct TimePrice {
  float linear = 0.0f, squared = 0.0f;
};

struct KernelConfig {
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
  int noise_knot_steps = 1;          // noise drawn every this many steps, linear in between
  std::uint32_t key0 = 0, key1 = 0;  // the noise generator's key (the seed)
  // Corner circles (off: corners = 0): centres at (+-corner_x, +-corner_y) in
  // the body frame (their radius is in cells, so it is the map view's).
  std::int32_t corners = 0;
  float corner_x_m = 0.0f, corner_y_m = 0.0f;
  // Braking into the sensor's shadow (off: unknown_stop_m = 0): at most this far.
  float unknown_stop_m = 0.0f;
  std::int32_t stop_checks = 1;           // 0: no braking-path probes (default MPPI)
  std::int32_t straight_lanes_of_64 = 0;  // samples k with k % 64 below this are driven straight
  // Where the ground under the robot (KernelCycle::ground) is unknown: 1
  // forbids only a pivot there, 0 applies every heading rule of its slope.
  std::int32_t ground_no_pivot = 0;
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
};

// The packed map (PlannerMap) as the kernel reads it.
struct MapView {
  const std::uint32_t* cells = nullptr;
  int stride = 0;
  float col0 = 0.0f, row0 = 0.0f;  // padded cell coordinates of the start
  float inv_res = 1.0f;
  float col_max = 0.0f, row_max = 0.0f;
  // A corner circle is blocked when its cell's squared distance to a blocked
  // cell (cells^2, PlannerMap bits 3-14) is at most this (-1: no corners).
  float corner_d2_max = -1.0f;
};

// The ground under the robot: unknown cells within sqrt(reach2) of the start
// read as heading cells with this code (heading bit and ascent yaw), or with
// KernelConfig::ground_no_pivot forbid only a pivot. Off: reach2 < 0.
struct GroundUnder {
  std::uint32_t heading = 0;
  float reach2 = -1.0f;
};

struct StartState {
  float yaw = 0.0f, cos = 1.0f, sin = 0.0f;
  float v_left = 0.0f, v_right = 0.0f;
};

struct KernelCycle {
  MapView map;
  GroundUnder ground;
  StartState start;
  float goal_x = 0.0f, goal_y = 0.0f;  // relative to the start
  std::uint32_t iteration = 0;         // the noise counter's third word
  const float* mean_left = nullptr;    // steps values
  const float* mean_right = nullptr;
};

}  // namespace ramp::core::plan_detail
