// Planner, vehicle and risk parameters (sections III-IV of the paper).
#pragma once

#include <cstdint>

#include "ramp/core/param_schema.hpp"

namespace ramp::core {

// Table I of the paper.
enum class Pipeline { kP1, kP2, kP3, kRamp };
inline constexpr ChoiceNames<Pipeline, 4> kPipelineNames{{{"p1", Pipeline::kP1},
                                                          {"p2", Pipeline::kP2},
                                                          {"p3", Pipeline::kP3},
                                                          {"ramp", Pipeline::kRamp}}};

// Which objective ranks the rollouts (docs/planner.md gives both exactly).
enum class CostKind { kRamp, kMinTime };
inline constexpr ChoiceNames<CostKind, 2> kCostKindNames{
    {{"ramp", CostKind::kRamp}, {"min_time", CostKind::kMinTime}}};

// Which reading of equation (1) ranks the rollouts (docs/planner.md, "Readings
// of equation (1)"). phi: squared as printed, or the time-to-go d / s_default.
// The third term: the printed denominator (all unknown time, not cut at TTR),
// or the unknown time up to TTR (a true mean); speeds linear as printed, or
// squared over the speed limit (convex, so the unknown speed is graded by
// alpha instead of jumping between full speed and a stop); TTR priced gamma
// TTR^2 as printed or gamma TTR (linear_ttr, shipped: alpha then also slows the
// robot on its way to a goal inside unknown space). The min-time baseline uses
// the same phi and TTR price, so P1-P3 stay comparable with RAMP. known_ttr:
// linear_ttr, but only a rollout that reaches the goal without entering
// unknown space on the way is "reached" (TTR < T); one that gets there through
// unknown space is priced by its progress like one that does not get there,
// so its unknown speed is alpha's whether or not the goal is within reach.
enum class CostReading {
  kLiteral,
  kLiteralTtr,
  kTimeToGo,
  kTimeToGoTtr,
  kSpeedSquared,
  kLinearTtr,
  kKnownTtr
};
inline constexpr ChoiceNames<CostReading, 7> kCostReadingNames{
    {{"literal", CostReading::kLiteral},
     {"literal_ttr", CostReading::kLiteralTtr},
     {"time_to_go", CostReading::kTimeToGo},
     {"time_to_go_ttr", CostReading::kTimeToGoTtr},
     {"speed_squared", CostReading::kSpeedSquared},
     {"linear_ttr", CostReading::kLinearTtr},
     {"known_ttr", CostReading::kKnownTtr}}};

// How rollouts treat unknown cells: as free space (pipeline 1), as obstacles
// (pipelines 2, 3) or as traversable space the cost function prices (RAMP).
enum class UnknownSpace { kFree, kImpenetrable, kCosted };
inline constexpr ChoiceNames<UnknownSpace, 3> kUnknownSpaceNames{
    {{"free", UnknownSpace::kFree},
     {"impenetrable", UnknownSpace::kImpenetrable},
     {"costed", UnknownSpace::kCosted}}};

struct VehicleParams {
  double length_m = 1.52;
  double width_m = 1.38;
  double track_width_m = 1.1;      // wheel centre to wheel centre, W in the tip constraint
  double track_slip_factor = 1.5;  // B_eff = factor * track width (skid-steer slip)
  double cog_height_m = 0.5;       // h in the tip constraint
  double max_wheel_speed_mps = 5.0;
  double max_wheel_accel_mps2 = 4.0;
  // Braking, |v| falling, may be quicker than speeding up: a drive's ramp
  // limits how hard it pushes, its brakes how hard it stops. 0: the same as
  // max_wheel_accel_mps2.
  double max_wheel_decel_mps2 = 0.0;
  // Braking while driving down a slope of risk.turn_slope_min_deg or more,
  // where the drives also hold the body against gravity. 0: the braking limit.
  double max_downhill_decel_mps2 = 0.0;
  // Grip: the largest lateral acceleration |v omega| the ground holds before
  // the body skids sideways, a limit of the platform on its terrain (every
  // pipeline, like the wheel limits; the tip constraint is RAMP's). 0: none.
  double max_lateral_accel_mps2 = 0.0;

  template <class V>
  void visit(V& v) {
    v.value("length_m", length_m, 0.1, 10.0, "m",
            "robot length: the planner's footprint must reach at least half of it forward");
    v.value("width_m", width_m, 0.1, 10.0, "m",
            "robot width: the planner's footprint must reach at least half of it sideways");
    v.value("track_width_m", track_width_m, 0.1, 5.0, "m", "left-right wheel distance W");
    v.value("track_slip_factor", track_slip_factor, 1.0, 20.0, "",
            "effective track width / geometric track width (skid-steer slip)");
    v.value("cog_height_m", cog_height_m, 0.05, 5.0, "m", "centre of gravity height h");
    v.value("max_wheel_speed_mps", max_wheel_speed_mps, 0.1, 20.0, "m/s", "wheel speed limit");
    v.value("max_wheel_accel_mps2", max_wheel_accel_mps2, 0.1, 50.0, "m/s^2",
            "wheel acceleration limit");
    v.value("max_wheel_decel_mps2", max_wheel_decel_mps2, 0.0, 50.0, "m/s^2",
            "wheel deceleration limit (|v| falling: the rollouts, the stop constraint, the "
            "stop when no plan is feasible); 0: max_wheel_accel_mps2");
    v.value("max_downhill_decel_mps2", max_downhill_decel_mps2, 0.0, 50.0, "m/s^2",
            "braking limit driving down a slope of risk.turn_slope_min_deg or more; 0: the "
            "braking limit");
    v.value("max_lateral_accel_mps2", max_lateral_accel_mps2, 0.0, 50.0, "m/s^2",
            "largest |v omega| before the body skids (every pipeline); 0: none");
  }
  // The deceleration the wheels brake at.
  [[nodiscard]] double brake_decel_mps2() const noexcept {
    return max_wheel_decel_mps2 > 0.0 ? max_wheel_decel_mps2 : max_wheel_accel_mps2;
  }
  // ... and driving down a slope.
  [[nodiscard]] double downhill_decel_mps2() const noexcept {
    return max_downhill_decel_mps2 > 0.0 ? max_downhill_decel_mps2 : brake_decel_mps2();
  }
};

// What the slope the robot stands on (risk.unknown_slope_reach_m) forbids in the
// unknown cells near it: every heading constraint of a slope cell, or only a
// pivot (the wheels turning opposite ways), which stalled or slid the simulated
// body at the hill30 crest while arcs forward carried it over.
enum class UnknownSlopeRule { kHeading, kNoPivot };
inline constexpr ChoiceNames<UnknownSlopeRule, 2> kUnknownSlopeRuleNames{
    {{"heading", UnknownSlopeRule::kHeading}, {"no_pivot", UnknownSlopeRule::kNoPivot}}};

// How the samples meet the rule against turning on slopes (the side-speed
// bound slope_max_side_diff_mps where xi >= xi_min, inside the heading band).
// reject: a sample whose sides differ by more is infeasible, as a state
// constraint. project: before the step, as the wheel limits are, the sampled
// wheel commands of such a state keep their mean speed and take the mean
// sequence's side difference, clamped to the bound (the noise perturbs the
// speed, not the turn); MPPI then averages commands that all obey it. With independent noise on
// each wheel almost no sample that climbs a slope keeps its sides within the bound for every state
// (about 0.14 a noise knot at 0.2 m/s), so under reject the feasible samples were those that stop
// short of the slope, and the robot stood at its foot or on it (docs/planner.md "Turning on slopes:
// projected samples").
enum class SlopeTurnSampling { kReject, kProject };
inline constexpr ChoiceNames<SlopeTurnSampling, 2> kSlopeTurnSamplingNames{
    {{"reject", SlopeTurnSampling::kReject}, {"project", SlopeTurnSampling::kProject}}};

// Where the heading rules (lambda2, the side-speed bound) hold. slope: on
// every cell of xi >= xi_min, as equation (7) reads literally; a traverse
// along a side slope of xi_min or more is then never allowed. climb: where
// the plan "involves climbing a slope" (the paper's words): the slope along
// the heading, atan(tan xi cos theta), is xi_min or more. A traverse (theta
// near 90 deg) climbs nothing and is free; a heading between lambda2 and the
// climbing deviation acos(tan xi_min / tan xi) is the diagonal climb the rule
// forbids (docs/planner.md "Where the heading rule holds").
enum class HeadingRule { kSlope, kClimb };
inline constexpr ChoiceNames<HeadingRule, 2> kHeadingRuleNames{
    {{"slope", HeadingRule::kSlope}, {"climb", HeadingRule::kClimb}}};

struct RiskParams {
  double max_slope_deg = 45.0;        // lambda1
  double turn_slope_min_deg = 15.0;   // xi_min
  double max_heading_dev_deg = 30.0;  // lambda2
  double tip_safety_factor = 1.0;     // lambda3
  // Turning on slopes, as the paper's text asks for it ("to prevent turning
  // on slopes at all times"): where xi >= xi_min the sides' speeds may differ
  // by at most this. 0: off, the heading constraint (lambda2) alone. On a
  // 30 deg slope a skid-steer body moves at about its slower side's speed, so
  // a turn the heading band allows stalls the climb (docs/hil.md "Restart on
  // the slope").
  double slope_max_side_diff_mps = 0.0;
  // The ground the robot stands on, where the map does not know it: unknown
  // cells within this distance of the robot take the slope of the nearest
  // heading-constrained cell within it of the robot (0: off). At a crest the
  // cells under the front wheels are unseen while the rear ones are still on
  // the slope; without it the robot turned there and slid back down.
  double unknown_slope_reach_m = 0.0;
  UnknownSlopeRule unknown_slope_rule = UnknownSlopeRule::kNoPivot;
  SlopeTurnSampling slope_turn_sampling = SlopeTurnSampling::kProject;
  HeadingRule heading_rule = HeadingRule::kClimb;

  template <class V>
  void visit(V& v) {
    v.value("max_slope_deg", max_slope_deg, 1.0, 89.0, "deg", "lambda1: steepest slope driven");
    v.value("turn_slope_min_deg", turn_slope_min_deg, 0.0, 89.0, "deg",
            "xi_min: slope from which the heading constraint applies");
    v.value("max_heading_dev_deg", max_heading_dev_deg, 0.0, 90.0, "deg",
            "lambda2: largest heading deviation from steepest ascent/descent on slopes");
    v.value("tip_safety_factor", tip_safety_factor, 0.01, 10.0, "",
            "lambda3 in v^2/R <= lambda3 W g / (2h)");
    v.value("slope_max_side_diff_mps", slope_max_side_diff_mps, 0.0, 20.0, "m/s",
            "largest |v_right - v_left| where xi >= xi_min (no turning on slopes); 0: off");
    v.value("unknown_slope_reach_m", unknown_slope_reach_m, 0.0, 10.0, "m",
            "unknown cells this close to the robot take the slope of the nearest slope cell "
            "this close to it, for the heading constraints (the ground under a robot at a "
            "crest); 0: off");
    v.choice("unknown_slope_rule", unknown_slope_rule, kUnknownSlopeRuleNames,
             "what that slope forbids there: every heading constraint of a slope cell "
             "(heading), or only pivoting, the wheels turning opposite ways (no_pivot)");
    v.choice("slope_turn_sampling", slope_turn_sampling, kSlopeTurnSamplingNames,
             "how samples meet slope_max_side_diff_mps: reject (a sample turning on a slope "
             "is infeasible) or project (there each sample keeps its speed and takes the mean "
             "plan's side difference, clamped to the bound, before each step)");
    v.choice("heading_rule", heading_rule, kHeadingRuleNames,
             "where lambda2 and the side-speed bound hold: slope (every cell of xi >= xi_min) or "
             "climb (where the slope along the heading, atan(tan xi cos theta), is xi_min or "
             "more: a traverse along a side slope is free)");
  }
};

struct PlannerParams {
  Pipeline pipeline = Pipeline::kRamp;
  // Set by apply_pipeline_preset() from `pipeline`; the struct defaults are RAMP's.
  CostKind cost = CostKind::kRamp;
  CostReading reading = CostReading::kLinearTtr;
  UnknownSpace unknown_space = UnknownSpace::kCosted;
  bool risk_constraints = true;
  double horizon_s = 10.0;
  double rate_hz = 20.0;
  int samples = 8192;
  int iterations = 1;  // MPPI iterations per plan() call (one call per cycle)
  int threads = 2;
  double noise_std_mps = 0.8;
  double noise_knot_s = 1.0;  // noise knots this far apart, linear in between
  double temperature = 0.02;
  int smoothing_half_window = 4;  // Savitzky-Golay window 2n+1 on the mean controls; 0 = off
  double alpha = 60.0;
  double beta = 0.99;
  double gamma = 50.0;
  double s_default_mps = 0.1;
  double goal_radius_m = 1.0;
  double footprint_radius_m = 0.8;  // blocked cells grown by this much (>= half the width)
  // Corner circles: four discs of this radius at (+-x, +-y) in the body frame,
  // checked at every state against the distance to the nearest blocked cell, so
  // the wheels' sweep while turning is seen (a centre disc the size of the body
  // would close the gaps a rectangle passes). Radius 0: off.
  double footprint_corner_x_m = 0.0;
  double footprint_corner_y_m = 0.0;
  double footprint_corner_radius_m = 0.0;
  // The stop constraint's braking path starts this long after each probed
  // state, at that state's speed: v t + v^2 / 2a. Covers what the rollouts do
  // not model: the command's period, the drives' response, and MPPI easing
  // into a brake over a few cycles. 0: braking at once.
  double stop_reaction_s = 0.0;
  // Where unknown space is costed: the braking path may reach at most this far
  // into the sensor's shadow (map shadow_range_m; 0: off), so the robot never
  // out-drives its view over a crest by more than this.
  double unknown_stop_m = 0.0;
  // Share of the rollouts driven straight: both wheels at the mean's speed plus
  // one noise (64ths). On slopes, where the sides' speeds may barely differ, the
  // independently perturbed rollouts are nearly all infeasible.
  double straight_noise_share = 0.0;
  // The stop constraint: every few states and at the horizon's end the
  // braking path (and, with corner circles, the leading corners on it) must
  // keep clear of blocked and too steep cells. This project's addition to
  // MPPI; the paper's baselines (default MPPI) have none (apply_paper_baseline).
  bool stop_checks = true;
  std::uint64_t seed = 1;

  template <class V>
  void visit(V& v) {
    v.choice("pipeline", pipeline, kPipelineNames,
             "mapping + cost + unknown-space preset of Table I");
    v.choice("cost", cost, kCostKindNames,
             "rollout objective: ramp = equation (1), min_time = fixed-horizon baseline "
             "(set by the pipeline preset)");
    v.choice("reading", reading, kCostReadingNames,
             "reading of equation (1): phi squared or time-to-go, third term over all unknown "
             "time or up to TTR, speeds linear or squared, TTR squared or linear, the goal "
             "reached through unknown space or only through known space (docs/planner.md)");
    v.choice("unknown_space", unknown_space, kUnknownSpaceNames,
             "unknown cells: free, impenetrable, or costed by the objective "
             "(set by the pipeline preset)");
    v.value("risk_constraints", risk_constraints, false, true, "",
            "enforce slope, heading-on-slope and tip limits (set by the pipeline preset)");
    v.value("horizon_s", horizon_s, 0.5, 30.0, "s", "planning horizon T");
    v.value("rate_hz", rate_hz, 1.0, 100.0, "Hz", "planner frequency f; rollout step 1/f");
    v.value("samples", samples, 16, 65536, "",
            "MPPI rollouts K per iteration (rounded up to a multiple of 64)");
    v.value("iterations", iterations, 1, 1000, "", "MPPI iterations per planning cycle");
    v.value("threads", threads, 1, 64, "", "TBB arena concurrency for the planner");
    v.value("noise_std_mps", noise_std_mps, 0.0, 10.0, "m/s", "wheel velocity noise std");
    v.value("noise_knot_s", noise_knot_s, 0.0, 10.0, "s",
            "noise is drawn at knots this far apart and interpolated (0 = every step)");
    v.value("temperature", temperature, 1e-6, 1e6, "",
            "MPPI temperature, relative to the mean minus the minimum feasible cost");
    v.value("smoothing_half_window", smoothing_half_window, 0, 20, "steps",
            "Savitzky-Golay half window n (window 2n+1) on the controls; 0 = off");
    v.value("alpha", alpha, 0.0, 1e6, "", "weight of the unknown-space speed term");
    v.value("beta", beta, 0.5, 1.0, "", "weight of the TTR term vs the transition term");
    v.value("gamma", gamma, 0.0, 1e4, "", "weight of squared times");
    v.value("s_default_mps", s_default_mps, 0.01, 10.0, "m/s", "post-rollout speed heuristic");
    v.value("goal_radius_m", goal_radius_m, 0.1, 20.0, "m", "goal region radius");
    v.value("footprint_radius_m", footprint_radius_m, 0.0, 5.0, "m",
            "blocked cells are grown by this radius: the rollouts check the robot centre");
    v.value("footprint_corner_x_m", footprint_corner_x_m, 0.0, 5.0, "m",
            "corner circles' centres at +-x forward of the robot centre (the axles)");
    v.value("footprint_corner_y_m", footprint_corner_y_m, 0.0, 5.0, "m",
            "corner circles' centres at +-y left of the robot centre (the wheels)");
    v.value("footprint_corner_radius_m", footprint_corner_radius_m, 0.0, 2.0, "m",
            "four circles of this radius at (+-x, +-y) must keep clear of blocked cells at "
            "every state and on the braking path (cell centre to cell centre); 0: off");
    v.value("stop_reaction_s", stop_reaction_s, 0.0, 2.0, "s",
            "the stop constraint brakes this long after each probed state (braking path "
            "v t + v^2 / 2a): command period, drive response, MPPI easing into a brake");
    v.value("straight_noise_share", straight_noise_share, 0.0, 1.0, "",
            "share of the rollouts driven straight, both wheels at the mean's speed plus one "
            "noise (rounded to 64ths); the rest perturb each wheel on its own");
    v.value("unknown_stop_m", unknown_stop_m, 0.0, 20.0, "m",
            "where unknown space is costed, the braking path may reach at most this far into "
            "the sensor's shadow (needs map.shadow_range_m; what a crest hides may stand just "
            "past it); 0: off");
    v.value("stop_checks", stop_checks, false, true, "",
            "stop constraint: the braking path from every few states and the horizon's end "
            "keeps clear of blocked and too steep cells (false: default MPPI, the paper's "
            "baselines)");
    v.value("seed", seed, std::uint64_t{0}, ~std::uint64_t{0}, "", "noise generator seed");
  }
};

}  // namespace ramp::core
