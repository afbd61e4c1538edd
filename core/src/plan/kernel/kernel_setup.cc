// The kernel's inputs from the parameters (kernel_setup.hpp).
#include "kernel_setup.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>

namespace ramp::core::plan_detail {
namespace {

constexpr double kGravity = 9.80665;
constexpr double kDegToRad = std::numbers::pi / 180.0;

// The reading of equation (1) as the kernel's uniform selectors.
void set_reading(const PlannerParams& params, const VehicleParams& vehicle, int steps,
                 KernelConfig& cfg) noexcept {
  const CostReading r = params.reading;
  cfg.phi_time_to_go = (r == CostReading::kLiteral || r == CostReading::kLiteralTtr) ? 0 : 1;
  cfg.cut_at_ttr = (r == CostReading::kLiteral || r == CostReading::kTimeToGo) ? 0 : 1;
  const bool known_ttr = r == CostReading::kKnownTtr;
  const bool linear_ttr = r == CostReading::kLinearTtr || known_ttr;
  const bool squared = r == CostReading::kSpeedSquared || linear_ttr;
  const auto gamma = static_cast<float>(params.gamma);
  cfg.stretch_price = {0.0f, gamma};
  // Reaching the goal a second earlier is worth beta gamma, not 2 beta gamma
  // TTR: about what a second of progress at full speed is worth to a rollout
  // that does not reach it (beta v_max / s_default), so alpha prices the
  // unknown speed on the way to a goal inside unknown space too.
  cfg.ttr_price = linear_ttr ? TimePrice{gamma, 0.0f} : TimePrice{0.0f, gamma};
  cfg.speed_linear = squared ? 0.0f : 1.0f;
  cfg.speed_quadratic = squared ? static_cast<float>(1.0 / vehicle.max_wheel_speed_mps) : 0.0f;
  // A rollout that stays in known space has one known stretch, [0, TTR]: it
  // pays for its time there like any other (else never reaching unknown
  // space is free and known-space speed has almost no price).
  cfg.known_only_first_term = squared ? 1.0f : 0.0f;
  // The mean over the unknown time, but over at most half the horizon: long
  // stretches are then priced per second (the same speed whatever their
  // length), short ones as printed.
  cfg.max_unknown_steps = squared ? static_cast<float>(0.5 * steps) : 0.0f;
  // Time to reach credited only along known space: with the goal within
  // reach through unknown space, a second saved is worth beta gamma there
  // against the beta v / s_default of progress it is worth otherwise, and
  // the unknown speed jumped from alpha's ~2 m/s to ~4.5 m/s (hill30 crest,
  // docs/planner.md "The goal within reach").
  cfg.ttr_known_only = known_ttr ? 1 : 0;
}

// The risk constraints: one |v omega| bound (the ground's grip for every
// pipeline, the paper's tip limit lambda3 for RAMP, whichever is lower) and
// the heading rules on slopes.
void set_risk(const PlannerParams& params, const VehicleParams& vehicle, const RiskParams& risk,
              KernelConfig& cfg) noexcept {
  if (vehicle.max_lateral_accel_mps2 > 0.0) {
    cfg.tip_limit = static_cast<float>(vehicle.max_lateral_accel_mps2);
  }
  if (!params.risk_constraints) return;
  cfg.tip_limit =
      std::min(cfg.tip_limit, static_cast<float>(risk.tip_safety_factor * vehicle.track_width_m *
                                                 kGravity / (2.0 * vehicle.cog_height_m)));
  cfg.heading_limit_rad = static_cast<float>(risk.max_heading_dev_deg * kDegToRad);
  cfg.heading_rules = 1;
  cfg.climb_only = risk.heading_rule == HeadingRule::kClimb ? 1 : 0;
  if (risk.slope_max_side_diff_mps > 0.0) {
    cfg.slope_side_diff_mps = static_cast<float>(risk.slope_max_side_diff_mps);
    cfg.project_slope_turn = risk.slope_turn_sampling == SlopeTurnSampling::kProject ? 1 : 0;
  }
  if (risk.unknown_slope_reach_m > 0.0) {
    cfg.ground_no_pivot = risk.unknown_slope_rule == UnknownSlopeRule::kNoPivot ? 1 : 0;
  }
}

// The slope the robot stands on: the heading-constrained cell nearest the
// start within risk.unknown_slope_reach_m (none: the unknown cells there get
// no slope either, as without the key).
GroundUnder ground_under(const RiskParams& risk, const PlannerMap& map,
                         const MapView& view) noexcept {
  const double reach_cells = risk.unknown_slope_reach_m / map.resolution_m();
  const int r = static_cast<int>(std::ceil(reach_cells));
  const int c0 = static_cast<int>(view.col0), r0 = static_cast<int>(view.row0);
  const std::uint32_t* cells = map.cells();
  double best = reach_cells * reach_cells;
  GroundUnder g;
  for (int dr = -r; dr <= r; ++dr) {
    for (int dc = -r; dc <= r; ++dc) {
      const int row = r0 + dr, col = c0 + dc;
      if (row < 0 || col < 0 || row >= map.padded_height() || col >= map.padded_width()) continue;
      const std::uint32_t cell = cells[static_cast<std::size_t>(row) * map.padded_width() + col];
      const double d2 = static_cast<double>(dr * dr + dc * dc);
      if ((cell & kCellHeadingBit) == 0u || d2 > best) continue;
      best = d2;
      g.heading = cell & (kCellHeadingBit | (0xFFFFu << kCellClimbShift));
    }
  }
  // No slope near: no rule (a reach of -1 matches no state).
  g.reach2 = g.heading != 0u
                 ? static_cast<float>(risk.unknown_slope_reach_m * risk.unknown_slope_reach_m)
                 : -1.0f;
  return g;
}

MapView map_view(const PlannerParams& params, const PlannerMap& map,
                 const VehicleState& st) noexcept {
  MapView v;
  v.cells = map.cells();
  v.stride = map.padded_width();
  const double inv_res = 1.0 / map.resolution_m();
  v.inv_res = static_cast<float>(inv_res);
  v.col0 = static_cast<float>((st.x_m - map.origin_x_m()) * inv_res + 1.0);
  v.row0 = static_cast<float>((st.y_m - map.origin_y_m()) * inv_res + 1.0);
  if (params.footprint_corner_radius_m > 0.0) {
    const double r_cells = params.footprint_corner_radius_m * inv_res;
    v.corner_d2_max = static_cast<float>(r_cells * r_cells + 1e-6);  // the circle's edge counts
  }
  v.col_max = static_cast<float>(map.padded_width() - 1);
  v.row_max = static_cast<float>(map.padded_height() - 1);
  return v;
}

}  // namespace

KernelSizes kernel_sizes(const PlannerParams& p, const VehicleParams& v, int lanes) noexcept {
  KernelSizes s;
  s.steps = static_cast<int>(std::lround(p.horizon_s * p.rate_hz));
  s.samples = (std::max(p.samples, 2) + lanes - 1) / lanes * lanes;
  s.dt_s = static_cast<float>(1.0 / p.rate_hz);
  s.track_eff_m = static_cast<float>(v.track_width_m * v.track_slip_factor);
  s.noise_knot_steps = std::max(1, static_cast<int>(std::lround(p.noise_knot_s * p.rate_hz)));
  return s;
}

KernelConfig make_kernel_config(const PlannerParams& params, const VehicleParams& vehicle,
                                const RiskParams& risk, const KernelSizes& sizes) noexcept {
  KernelConfig cfg;
  const float dt_s = sizes.dt_s;
  cfg.steps = sizes.steps;
  cfg.samples = sizes.samples;
  cfg.dt_s = dt_s;
  cfg.max_wheel_mps = static_cast<float>(vehicle.max_wheel_speed_mps);
  cfg.max_dv_mps = static_cast<float>(vehicle.max_wheel_accel_mps2) * dt_s;
  cfg.max_brake_dv_mps = static_cast<float>(vehicle.brake_decel_mps2()) * dt_s;
  cfg.inv_track_m = 1.0f / sizes.track_eff_m;
  cfg.inv_two_decel = static_cast<float>(0.5 / vehicle.brake_decel_mps2());
  cfg.downhill_brake_dv_mps = static_cast<float>(vehicle.downhill_decel_mps2()) * dt_s;
  cfg.inv_two_decel_downhill = static_cast<float>(0.5 / vehicle.downhill_decel_mps2());
  cfg.stop_reaction_s = static_cast<float>(params.stop_reaction_s);
  cfg.stop_checks = params.stop_checks ? 1 : 0;
  cfg.unknown_stop_m = static_cast<float>(params.unknown_stop_m);
  cfg.straight_lanes_of_64 =
      static_cast<std::int32_t>(std::lround(params.straight_noise_share * 64.0));
  cfg.noise_std_mps = static_cast<float>(params.noise_std_mps);
  cfg.noise_knot_steps = sizes.noise_knot_steps;
  cfg.key0 = static_cast<std::uint32_t>(params.seed);
  cfg.key1 = static_cast<std::uint32_t>(params.seed >> 32);
  if (params.footprint_corner_radius_m > 0.0) {
    cfg.corners = 1;
    cfg.corner_x_m = static_cast<float>(params.footprint_corner_x_m);
    cfg.corner_y_m = static_cast<float>(params.footprint_corner_y_m);
  }
  cfg.goal_r2 = static_cast<float>(params.goal_radius_m * params.goal_radius_m);
  cfg.inv_s2 = static_cast<float>(1.0 / (params.s_default_mps * params.s_default_mps));
  cfg.inv_s = static_cast<float>(1.0 / params.s_default_mps);
  set_reading(params, vehicle, sizes.steps, cfg);
  cfg.alpha = static_cast<float>(params.alpha);
  cfg.beta = static_cast<float>(params.beta);
  set_risk(params, vehicle, risk, cfg);
  return cfg;
}

KernelCycle make_kernel_cycle(const PlannerParams& params, const RiskParams& risk,
                              const PlannerMap& map, const VehicleState& st, const GoalPoint& goal,
                              const float* mean_left, const float* mean_right) noexcept {
  KernelCycle cyc;
  cyc.map = map_view(params, map, st);
  if (params.risk_constraints && risk.unknown_slope_reach_m > 0.0) {
    cyc.ground = ground_under(risk, map, cyc.map);
  }
  cyc.start.yaw = static_cast<float>(st.yaw_rad);
  cyc.start.cos = static_cast<float>(std::cos(st.yaw_rad));
  cyc.start.sin = static_cast<float>(std::sin(st.yaw_rad));
  cyc.start.v_left = static_cast<float>(st.v_left_mps);
  cyc.start.v_right = static_cast<float>(st.v_right_mps);
  cyc.goal_x = static_cast<float>(goal.x_m - st.x_m);
  cyc.goal_y = static_cast<float>(goal.y_m - st.y_m);
  cyc.mean_left = mean_left;
  cyc.mean_right = mean_right;
  return cyc;
}

}  // namespace ramp::core::plan_detail
