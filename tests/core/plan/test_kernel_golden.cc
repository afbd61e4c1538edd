// The kernel's golden record: every pipeline preset and reading, and the
// optional rules (corners, braking limits, crest rules, slope turns), planned
// for a few cycles on the maps of the plan tests, hashed (FNV-1a) over every
// cost, command, trajectory point, sampled rollout and violation count. A
// refactor of the kernel must give the same bits. The digest depends on how
// the compiler contracts a * b + c into FMAs, so one is recorded per target:
// x86-64 with FMA (-march=native; the -O3 and the ASan -O1 builds agree) and
// aarch64 (the cross build, run under qemu). Elsewhere only the record's
// repeatability is asserted and the digest is printed.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <vector>

#include "plan_scenarios.hpp"
#include "plan_test_maps.hpp"
#include "ramp/core/map/map_params.hpp"
#include "ramp/core/pipeline_preset.hpp"

namespace ramp::core {
namespace {

// The digests recorded on the unmodified kernel (see the file comment).
#if defined(__x86_64__) && defined(__FMA__)
constexpr bool kCompare = true;
constexpr std::uint64_t kGoldenDigest = 0x0f419b93004a8bcfull;
#elif defined(__aarch64__)
constexpr bool kCompare = true;
constexpr std::uint64_t kGoldenDigest = 0x5a6be75ebd4bfecdull;
#else
constexpr bool kCompare = false;
constexpr std::uint64_t kGoldenDigest = 0;
#endif

struct Fnv1a {
  std::uint64_t h = 0xcbf29ce484222325ull;
  void bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 0x100000001b3ull;
  }
  template <class T>
  void add(const T& v) {
    bytes(&v, sizeof v);
  }
};

// The slope map of the determinism test, hidden beyond x = 31 m, with a
// 50 deg patch at (10, 22).
TerrainMap slope_map() {
  TerrainMap map = test::slope_rock_map();
  test::paint_slope(
      map, [](double x, double y) { return std::hypot(x - 10.0, y - 22.0) < 1.5; },
      50.0 * test::kDeg, 1.0);
  for (int r = 0; r < map.height; ++r) {
    for (int c = 155; c < map.width; ++c) map.hidden[map.index(c, r)] = 1;
  }
  return map;
}

// A crest: unknown under and ahead of the robot, a 30 deg slope behind it.
TerrainMap crest_map() {
  TerrainMap map = test::flat_map(400, 200, 0.1, CellState::kFree);
  test::paint(
      map, [](double x, double) { return x >= 10.0; }, CellState::kUnknown);
  test::paint_slope(
      map, [](double x, double) { return x > 5.0 && x < 10.0; }, 30.0 * test::kDeg, 0.0);
  for (int r = 0; r < map.height; ++r) {
    for (int c = 120; c < map.width; ++c) map.hidden[map.index(c, r)] = 1;
  }
  return map;
}

struct Case {
  PlannerParams params;
  VehicleParams vehicle;
  RiskParams risk;
  const TerrainMap* map;
  VehicleState start;
  GoalPoint goal;
};

void hash_plan(Fnv1a& f, const Planner& planner, PlanStatus status) {
  const Trajectory& tr = planner.trajectory();
  f.add(status);
  f.add(tr.cost);
  f.add(tr.reaches_goal);
  f.add(tr.time_to_reach_s);
  f.add(tr.feasible_samples);
  for (int n : tr.violated_samples) f.add(n);
  f.add(planner.command_left_mps());
  f.add(planner.command_right_mps());
  for (const TrajectoryPoint& p : tr.points) {
    f.add(p.t_s);
    f.add(p.x_m);
    f.add(p.y_m);
    f.add(p.yaw_rad);
    f.add(p.v_mps);
    f.add(p.omega_radps);
    f.add(p.v_left_mps);
    f.add(p.v_right_mps);
    f.add(p.cell);
    f.add(p.slope_rad);
  }
  // Sampled rollouts: the stored controls and the per-sample costs.
  std::vector<RolloutPoint> pts(static_cast<std::size_t>(planner.rollout_points(10)) * 32);
  const std::size_t n = planner.copy_rollouts(pts, 32, 10);
  for (std::size_t i = 0; i < n; ++i) {
    f.add(pts[i].x_m);
    f.add(pts[i].y_m);
    f.add(pts[i].cost);
    f.add(pts[i].rollout);
  }
}

void hash_cost(Fnv1a& f, const RolloutCost& c) {
  f.add(c.status);
  f.add(c.total);
  f.add(c.transition_term);
  f.add(c.time_to_reach_term);
  f.add(c.unknown_speed_term);
  f.add(c.transitions);
  f.add(c.time_to_reach_s);
  f.add(c.reaches_goal);
  f.add(c.violations);
}

// Three cycles, each starting from the last plan's state 1, then a fixed
// turning sequence evaluated.
struct Tally {
  int ok_plans = 0;
  std::array<long, kViolationKinds> violated{};  // samples over every plan
};

std::uint64_t run_case(const Case& c, Tally& tally) {
  Fnv1a f;
  Planner planner(c.params, c.vehicle, c.risk);
  VehicleState s = c.start;
  for (int cycle = 0; cycle < 3; ++cycle) {
    const PlanStatus status = planner.plan(*c.map, s, c.goal);
    tally.ok_plans += status == PlanStatus::kOk ? 1 : 0;
    for (int b = 0; b < kViolationKinds; ++b) {
      tally.violated[b] += planner.trajectory().violated_samples[b];
    }
    hash_plan(f, planner, status);
    const TrajectoryPoint& p1 = planner.trajectory().points[1];
    s = {p1.x_m, p1.y_m, p1.yaw_rad, p1.v_left_mps, p1.v_right_mps};
  }
  std::vector<float> left(static_cast<std::size_t>(planner.steps()));
  std::vector<float> right(left.size());
  for (std::size_t t = 0; t < left.size(); ++t) {
    left[t] = 1.5f + 0.01f * static_cast<float>(t % 37);
    right[t] = 2.5f - 0.02f * static_cast<float>(t % 23);
  }
  hash_cost(f, planner.evaluate(*c.map, s, c.goal, left.data(), right.data()));
  return f.h;
}

PlannerParams preset(Pipeline pipeline, CostReading reading) {
  PlannerParams p = test::test_params(256, 2);
  MapParams map;
  apply_pipeline_preset(pipeline, map, p);
  p.reading = reading;
  return p;
}

std::vector<Case> cases(const std::vector<test::Scenario>& scenarios, const TerrainMap& slope,
                        const TerrainMap& crest) {
  std::vector<Case> out;
  constexpr Pipeline kPipelines[] = {Pipeline::kP1, Pipeline::kP2, Pipeline::kP3, Pipeline::kRamp};
  constexpr CostReading kReadings[] = {CostReading::kLiteral,      CostReading::kLiteralTtr,
                                       CostReading::kTimeToGo,     CostReading::kTimeToGoTtr,
                                       CostReading::kSpeedSquared, CostReading::kLinearTtr,
                                       CostReading::kKnownTtr};
  const VehicleState slope_start{5.0, 25.0, 0.1, 1.0, 1.2};
  const GoalPoint slope_goal{45.0, 30.0};
  std::size_t n = 0;
  for (Pipeline pipeline : kPipelines) {
    for (CostReading reading : kReadings) {
      const test::Scenario& sc = scenarios[n++ % scenarios.size()];
      VehicleState cruising = sc.start;
      cruising.v_left_mps = cruising.v_right_mps = 2.0;
      out.push_back({preset(pipeline, reading), {}, {}, &sc.map, cruising, sc.goal});
      out.push_back({preset(pipeline, reading), {}, {}, &slope, slope_start, slope_goal});
    }
  }
  // Every optional rule on: corners, reaction time, shadow stop, straight
  // share, braking and downhill limits, grip, the slope side-speed bound
  // projected, the ground under the robot (heading rule), every slope cell.
  Case all{
      preset(Pipeline::kRamp, CostReading::kKnownTtr), {}, {}, &slope, slope_start, slope_goal};
  all.params.footprint_corner_x_m = 0.5;
  all.params.footprint_corner_y_m = 0.55;
  all.params.footprint_corner_radius_m = 0.4;
  all.params.stop_reaction_s = 0.3;
  all.params.unknown_stop_m = 1.0;
  all.params.straight_noise_share = 0.25;
  all.vehicle.max_wheel_decel_mps2 = 5.0;
  all.vehicle.max_downhill_decel_mps2 = 1.0;
  all.vehicle.max_lateral_accel_mps2 = 3.0;
  all.risk.slope_max_side_diff_mps = 0.2;
  all.risk.unknown_slope_reach_m = 1.0;
  all.risk.unknown_slope_rule = UnknownSlopeRule::kHeading;
  all.risk.heading_rule = HeadingRule::kSlope;
  out.push_back(all);
  // The same at the crest, backing away from it: ground rule no_pivot, slope
  // turns rejected, the climb rule.
  Case crest_case = all;
  crest_case.map = &crest;
  crest_case.start = {10.5, 10.05, 0.0, -0.5, -0.4};
  crest_case.goal = {1.0, 12.0};
  crest_case.risk.unknown_slope_rule = UnknownSlopeRule::kNoPivot;
  crest_case.risk.slope_turn_sampling = SlopeTurnSampling::kReject;
  crest_case.risk.heading_rule = HeadingRule::kClimb;
  out.push_back(crest_case);
  crest_case.start = {11.0, 10.05, 0.0, 1.0, 1.0};
  crest_case.goal = {30.0, 10.0};
  crest_case.params.reading = CostReading::kSpeedSquared;
  out.push_back(crest_case);
  // The braking limits without the other rules (kernel rules: braking only),
  // and the crest rules without braking.
  Case braking = all;
  braking.params.straight_noise_share = 0.0;
  braking.risk.unknown_slope_reach_m = 0.0;
  out.push_back(braking);
  Case crest_only = all;
  crest_only.vehicle = VehicleParams{};
  out.push_back(crest_only);
  // Table I's baselines as the paper runs them (no stop checks, centre disc).
  for (Pipeline pipeline : {Pipeline::kP2, Pipeline::kP3}) {
    Case baseline{
        preset(pipeline, CostReading::kLinearTtr), {}, {}, &slope, slope_start, slope_goal};
    apply_paper_baseline(baseline.params);
    out.push_back(baseline);
  }
  return out;
}

TEST(KernelGolden, PlansMatchTheRecordedDigest) {
  std::vector<test::Scenario> scenarios;
  for (test::ScenarioId id : {test::ScenarioId::kEdge, test::ScenarioId::kCorridor,
                              test::ScenarioId::kPatches, test::ScenarioId::kGoalInKnown}) {
    scenarios.push_back(test::make_scenario(id));
  }
  const TerrainMap slope = slope_map();
  const TerrainMap crest = crest_map();
  const std::vector<Case> all = cases(scenarios, slope, crest);
  Fnv1a digest;
  Tally tally;
  for (std::size_t i = 0; i < all.size(); ++i) {
    const std::uint64_t h = run_case(all[i], tally);
    std::printf("case %2zu: %016llx\n", i, static_cast<unsigned long long>(h));
    digest.add(h);
  }
  std::printf("kernel golden digest: 0x%016llxull (%d plans kOk of %zu)\n",
              static_cast<unsigned long long>(digest.h), tally.ok_plans, 3 * all.size());
  // The record plans, and its samples break every kind of constraint.
  EXPECT_GT(tally.ok_plans, static_cast<int>(2 * all.size()));
  for (int b = 0; b < kViolationKinds; ++b) {
    EXPECT_GT(tally.violated[b], 0) << kViolationNames[b];
  }
  // Repeatable in any build: the first case again gives the same bits.
  Tally again;
  Fnv1a first;
  first.add(run_case(all.front(), again));
  Fnv1a head;
  head.add(run_case(all.front(), again));
  EXPECT_EQ(first.h, head.h);
  if constexpr (kCompare) {
    EXPECT_EQ(digest.h, kGoldenDigest);
  } else {
    std::printf("digest not compared: no digest recorded for this target\n");
  }
}

}  // namespace
}  // namespace ramp::core
