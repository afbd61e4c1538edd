// Planner behaviour on constructed maps (the scenarios of the paper's Fig. 7
// and the safety cases): K and iteration counts kept small for ASan and qemu.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "plan_scenarios.hpp"
#include "ramp/core/map/map_params.hpp"
#include "ramp/core/pipeline_preset.hpp"

namespace ramp::core {
namespace {

using test::kDeg;

constexpr int kSamples = 1024;
constexpr int kIterations = 40;

PlannerParams preset(Pipeline pipeline) {
  PlannerParams p = test::test_params(kSamples, kIterations);
  MapParams map;
  apply_pipeline_preset(pipeline, map, p);
  return p;
}

using Stats = test::SpeedStats;

Stats stats(const Trajectory& tr) { return test::speed_stats(tr); }

float mean_speed(const Trajectory& tr) {
  double sum = 0.0;
  for (const auto& p : tr.points) sum += std::abs(p.v_mps);
  return static_cast<float>(sum / tr.points.size());
}

void print(const char* name, const Trajectory& tr) {
  const Stats s = stats(tr);
  std::printf(
      "%-22s status %d cost %.1f max v %.2f known v %.2f (%d) unknown v %.2f (%d) occ %d "
      "end (%.1f, %.1f)\n",
      name, static_cast<int>(tr.status), tr.cost, s.max_mps, s.mean_known_mps, s.known,
      s.mean_unknown_mps, s.unknown, s.occupied, s.final_x_m, s.final_y_m);
}

const Trajectory& plan_once(Planner& planner, const TerrainMap& map, const VehicleState& start,
                            const GoalPoint& goal, const char* name) {
  planner.plan(map, start, goal);
  print(name, planner.trajectory());
  return planner.trajectory();
}

TEST(PlannerBehaviour, OpenKnownFieldStraightToTheGoalNearTopSpeed) {
  const TerrainMap map = test::flat_map(300, 300, 0.2, CellState::kFree);
  for (Pipeline pl : {Pipeline::kRamp, Pipeline::kP3}) {
    Planner planner(preset(pl), VehicleParams{}, RiskParams{});
    const auto& tr = plan_once(planner, map, VehicleState{5.0, 30.0, 0.0, 0.0, 0.0},
                               GoalPoint{58.0, 30.0}, "open field");
    ASSERT_EQ(tr.status, PlanStatus::kOk);
    const Stats s = stats(tr);
    EXPECT_GT(s.max_mps, 4.5f);
    EXPECT_GT(s.mean_known_mps, 4.0f);
    for (const auto& p : tr.points) EXPECT_NEAR(p.y_m, 30.0, 1.5);
    EXPECT_GT(s.final_x_m, 45.0);
  }
}

// Known field for x < 25 m, unknown beyond, the goal far beyond the horizon,
// with equation (1) read literally (reading: literal): P1 keeps top speed into
// the unknown. RAMP slows down more with larger alpha, but in metres and with
// s_default = 0.1 m/s the cost-to-go phi outweighs alpha * (mean unknown
// speed) unless alpha is ~1e4 or more (docs/planner.md, "Readings of equation
// (1)"); at 1e5 it stops short of the unknown rather than enter it. The
// shipped reading's behaviour is in test_unknown_space.cc.
TEST(PlannerBehaviour, LiteralReadingKnownFieldEndingInUnknown) {
  TerrainMap map = test::flat_map(300, 300, 0.2, CellState::kFree);
  test::paint(
      map, [](double x, double) { return x >= 25.0; }, CellState::kUnknown);
  const VehicleState start{10.0, 30.0, 0.0, 5.0, 5.0};
  const GoalPoint goal{80.0, 30.0};
  const double alphas[3] = {60.0, 3e4, 1e5};
  Stats s[3];
  float mean_v[3] = {};
  for (int i = 0; i < 3; ++i) {
    PlannerParams p = preset(Pipeline::kRamp);
    p.reading = CostReading::kLiteral;
    p.alpha = alphas[i];
    Planner planner(p, VehicleParams{}, RiskParams{});
    char name[32];
    std::snprintf(name, sizeof name, "ramp alpha %.0f", alphas[i]);
    s[i] = stats(plan_once(planner, map, start, goal, name));
    mean_v[i] = mean_speed(planner.trajectory());
  }
  EXPECT_GT(s[0].mean_unknown_mps, 4.5f);  // alpha = 60: no measurable slowdown
  EXPECT_LT(s[1].mean_unknown_mps, s[0].mean_unknown_mps);
  EXPECT_LT(s[1].mean_unknown_mps, s[1].mean_known_mps);
  EXPECT_LT(mean_v[1], mean_v[0]);
  EXPECT_LT(mean_v[2], mean_v[1]);
  EXPECT_LT(mean_v[2], 3.5f);
  EXPECT_LT(s[2].final_x_m, 27.0);  // stops at the boundary
  PlannerParams p1_params = preset(Pipeline::kP1);
  p1_params.reading = CostReading::kLiteral;
  Planner p1(p1_params, VehicleParams{}, RiskParams{});
  const Stats s1 = stats(plan_once(p1, map, start, goal, "p1"));
  EXPECT_GT(s1.mean_unknown_mps, 4.5f);
}

// Known space is a 15 m disc around the robot: with unknown impenetrable the
// fixed 10 s horizon must fit inside it, so P3 plans slow and curving (Fig. 7c).
TEST(PlannerBehaviour, ImpenetrableUnknownGivesSlowCurvingPlansInKnownSpace) {
  TerrainMap map = test::flat_map(300, 300, 0.2, CellState::kUnknown);
  test::paint(
      map, [](double x, double y) { return std::hypot(x - 10.0, y - 30.0) < 15.0; },
      CellState::kFree);
  const VehicleState start{10.0, 30.0, 0.0, 0.0, 0.0};
  const GoalPoint goal{58.0, 30.0};
  Planner p3(preset(Pipeline::kP3), VehicleParams{}, RiskParams{});
  const Trajectory& tr = plan_once(p3, map, start, goal, "p3 known disc");
  ASSERT_EQ(tr.status, PlanStatus::kOk);
  const Stats s3 = stats(tr);
  EXPECT_EQ(s3.unknown, 0);
  EXPECT_EQ(s3.occupied, 0);
  EXPECT_LT(s3.mean_known_mps, 2.5f);
  float path_m = 0.0f;
  for (std::size_t i = 1; i < tr.points.size(); ++i) {
    path_m += static_cast<float>(std::hypot(tr.points[i].x_m - tr.points[i - 1].x_m,
                                            tr.points[i].y_m - tr.points[i - 1].y_m));
  }
  const double chord = std::hypot(s3.final_x_m - start.x_m, s3.final_y_m - start.y_m);
  // The paper's P3 also curves (with the time-to-go phi of the shipped reading
  // this one does: 16.5 m for a 14.2 m chord); only report it.
  std::printf("p3 path %.1f m, chord %.1f m\n", path_m, chord);
  // RAMP's rollouts may run on into the unknown (slowly), so they need not fit
  // in the disc: fast in the known space (Fig. 7d against 7c).
  Planner ramp(preset(Pipeline::kRamp), VehicleParams{}, RiskParams{});
  const Stats sr = stats(plan_once(ramp, map, start, goal, "ramp known disc"));
  EXPECT_GT(sr.mean_known_mps, s3.mean_known_mps + 1.0f);
  EXPECT_LT(sr.mean_unknown_mps, 0.6f * sr.mean_known_mps);
}

// A 30 deg hill ascending along +x for 20 <= x <= 40, the goal up and to the
// side: RAMP's plan keeps theta <= lambda2 wherever xi >= xi_min.
TEST(PlannerBehaviour, SlopeIsClimbedStraightUp) {
  TerrainMap map = test::flat_map(300, 300, 0.2, CellState::kFree);
  test::paint_slope(
      map, [](double x, double) { return x >= 20.0 && x <= 40.0; }, 30.0 * kDeg, 0.0);
  const VehicleState start{12.0, 20.0, 0.4, 2.0, 2.0};
  const GoalPoint goal{48.0, 45.0};
  for (Pipeline pl : {Pipeline::kRamp, Pipeline::kP3}) {
    Planner planner(preset(pl), VehicleParams{}, RiskParams{});
    const Trajectory& tr = plan_once(planner, map, start, goal, "slope");
    ASSERT_EQ(tr.status, PlanStatus::kOk);
    float worst_deg = 0.0f;
    int on_slope = 0;
    for (const TrajectoryPoint& p : tr.points) {
      if (!(p.slope_rad >= 15.0 * kDeg)) continue;
      ++on_slope;
      double dev = std::remainder(static_cast<double>(p.yaw_rad), std::numbers::pi);
      worst_deg = std::max(worst_deg, static_cast<float>(std::abs(dev) / kDeg));
    }
    std::printf("  %s: %d states on the slope, worst heading deviation %.1f deg\n",
                pl == Pipeline::kRamp ? "ramp" : "p3", on_slope, worst_deg);
    if (pl == Pipeline::kRamp) {
      EXPECT_GT(on_slope, 20);
      EXPECT_LE(worst_deg, 30.0f);
    }
  }
}

// Rocks scattered between the robot and the goal: no state in an occupied cell.
TEST(PlannerBehaviour, ObstacleFieldIsAvoided) {
  TerrainMap map = test::flat_map(300, 300, 0.2, CellState::kFree);
  std::uint32_t lcg = 12345u;
  const auto next = [&lcg] {
    lcg = lcg * 1664525u + 1013904223u;
    return static_cast<double>(lcg >> 8) / 16777216.0;
  };
  for (int i = 0; i < 40; ++i) {
    const double cx = 15.0 + 30.0 * next(), cy = 18.0 + 24.0 * next();
    test::paint(
        map, [&](double x, double y) { return std::hypot(x - cx, y - cy) < 1.0; },
        CellState::kOccupied);
  }
  const VehicleState start{5.0, 30.0, 0.0, 0.0, 0.0};
  const GoalPoint goal{55.0, 30.0};
  for (Pipeline pl : {Pipeline::kRamp, Pipeline::kP1}) {
    PlannerParams p = preset(pl);
    Planner converged(p, VehicleParams{}, RiskParams{});
    p.iterations = 8;  // later cycles start warm (cheap under qemu)
    Planner planner(p, VehicleParams{}, RiskParams{});
    VehicleState s = start;
    // A few receding-horizon cycles through the field, 0.5 s apart.
    ASSERT_EQ(converged.plan(map, s, goal), PlanStatus::kOk);
    EXPECT_EQ(stats(converged.trajectory()).occupied, 0);
    for (int cycle = 0; cycle < 6; ++cycle) {
      planner.plan(map, s, goal);
      const Trajectory& tr = planner.trajectory();
      ASSERT_NE(tr.status, PlanStatus::kBadInput);
      EXPECT_EQ(stats(tr).occupied, 0) << "cycle " << cycle;
      const TrajectoryPoint& next_state = tr.points[10];  // advance 0.5 s
      s = VehicleState{next_state.x_m, next_state.y_m, next_state.yaw_rad, next_state.v_left_mps,
                       next_state.v_right_mps};
    }
    print("obstacle field end", planner.trajectory());
  }
}

// A wall across the whole map between the robot and the goal: the plan stops
// before it. Too close to stop: every rollout is infeasible, a controlled stop.
TEST(PlannerBehaviour, GoalBehindAWallGivesAStop) {
  TerrainMap map = test::flat_map(300, 300, 0.2, CellState::kFree);
  test::paint(
      map, [](double x, double) { return x >= 20.0 && x < 21.0; }, CellState::kOccupied);
  const GoalPoint goal{40.0, 30.0};
  {
    Planner planner(preset(Pipeline::kRamp), VehicleParams{}, RiskParams{});
    const Trajectory& tr =
        plan_once(planner, map, VehicleState{8.0, 30.0, 0.0, 4.0, 4.0}, goal, "wall ahead");
    EXPECT_EQ(tr.status, PlanStatus::kOk);
    EXPECT_EQ(stats(tr).occupied, 0);
    // It ends where it can still brake to a stop short of the wall.
    const TrajectoryPoint& end = tr.points.back();
    // (The braking path follows the end heading, not the x axis.)
    EXPECT_LT(end.x_m + std::cos(end.yaw_rad) * end.v_mps * std::abs(end.v_mps) / (2.0 * 4.0),
              20.0);
  }
  {
    // Driving it for 8 s: 0.1 s per cycle, the plan warm-started.
    PlannerParams p = preset(Pipeline::kRamp);
    p.samples = 256;
    p.iterations = 2;
    Planner planner(p, VehicleParams{}, RiskParams{});
    VehicleState s{8.0, 30.0, 0.0, 4.0, 4.0};
    for (int cycle = 0; cycle < 80; ++cycle) {
      ASSERT_EQ(planner.plan(map, s, goal), PlanStatus::kOk) << "cycle " << cycle;
      ASSERT_NE(planner.trajectory().points[1].cell, CellState::kOccupied);
      const TrajectoryPoint& n = planner.trajectory().points[2];
      s = VehicleState{n.x_m, n.y_m, n.yaw_rad, n.v_left_mps, n.v_right_mps};
      ASSERT_NE(n.cell, CellState::kOccupied);
    }
    const double v = 0.5 * (s.v_left_mps + s.v_right_mps);
    std::printf("wall, driven: x %.2f y %.2f yaw %.2f v %.2f\n", s.x_m, s.y_m, s.yaw_rad, v);
    EXPECT_LT(s.x_m, 20.0 - 0.8);  // short of the wall grown by the footprint
    // Not closing in on the wall, not necessarily at rest: with few samples and
    // iterations the robot creeps along it (phi is a straight-line cost-to-go).
    EXPECT_LT(v * std::cos(s.yaw_rad), 1.0);
    EXPECT_LT(std::abs(v), 2.5);
  }
  {
    Planner planner(preset(Pipeline::kRamp), VehicleParams{}, RiskParams{});
    const Trajectory& tr =
        plan_once(planner, map, VehicleState{18.8, 30.0, 0.0, 5.0, 5.0}, goal, "wall too close");
    EXPECT_EQ(tr.status, PlanStatus::kAllInfeasible);
    // Braking at the wheel acceleration limit from 5 m/s: 4 m/s^2 * 0.05 s per step.
    EXPECT_NEAR(planner.command_left_mps(), 4.8f, 1e-4f);
    EXPECT_NEAR(planner.command_right_mps(), 4.8f, 1e-4f);
    EXPECT_FLOAT_EQ(tr.points.back().v_mps, 0.0f);
  }
}

TEST(PlannerBehaviour, BadInputIsAStopWithFiniteCommands) {
  const TerrainMap map = test::flat_map(100, 100, 0.2, CellState::kFree);
  Planner planner(preset(Pipeline::kRamp), VehicleParams{}, RiskParams{});
  EXPECT_EQ(planner.plan(map, VehicleState{NAN, 5.0, 0.0, 2.0, 2.0}, GoalPoint{15.0, 10.0}),
            PlanStatus::kBadInput);
  EXPECT_NEAR(planner.command_left_mps(), 1.8f, 1e-4f);
  EXPECT_EQ(planner.plan(map, VehicleState{5.0, 5.0, 0.0, NAN, 2.0}, GoalPoint{15.0, 10.0}),
            PlanStatus::kBadInput);
  EXPECT_FLOAT_EQ(planner.command_left_mps(), 0.0f);
  EXPECT_TRUE(std::isfinite(planner.command_right_mps()));
  EXPECT_EQ(planner.plan(map, VehicleState{5.0, 5.0, 0.0, 0.0, 0.0}, GoalPoint{INFINITY, 10.0}),
            PlanStatus::kBadInput);
  TerrainMap empty;
  EXPECT_EQ(planner.plan(empty, VehicleState{}, GoalPoint{}), PlanStatus::kBadInput);
  for (const auto& p : planner.trajectory().points) EXPECT_TRUE(std::isfinite(p.v_left_mps));
}

}  // namespace
}  // namespace ramp::core
