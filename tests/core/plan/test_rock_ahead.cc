// A rock appears in the map ahead of a robot at speed, its back unseen
// (unknown): driven cycle by cycle, the plan passes it or stops, never
// commands a trajectory into it and never runs out of feasible samples.
// The ramp-sim hill30 failure (docs/planner.md, "Rocks seen late").
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "plan_test_maps.hpp"
#include "ramp/core/map/map_params.hpp"
#include "ramp/core/pipeline_preset.hpp"

namespace ramp::core {
namespace {

constexpr double kRockX = 14.0, kRockY = 30.0, kRockR = 0.7;

// The rock's front half occupied, its shadow behind it unknown.
void add_rock(TerrainMap& map) {
  test::paint(
      map, [](double x, double y) { return x > kRockX && std::abs(y - kRockY) < kRockR + 0.3; },
      CellState::kUnknown);
  test::paint(
      map,
      [](double x, double y) {
        return x <= kRockX + 0.2 && std::hypot(x - kRockX, y - kRockY) < kRockR;
      },
      CellState::kOccupied);
}

// RAMP's preset on the test planner (K 1024, 2 threads, 2 iterations).
PlannerParams ramp_params() {
  PlannerParams p = test::test_params(1024, 2);
  MapParams mp;
  apply_pipeline_preset(Pipeline::kRamp, mp, p);
  p.iterations = 2;
  return p;
}

TEST(RockAhead, PassesOrStopsWithoutAnInfeasibleCommand) {
  TerrainMap map = test::flat_map(300, 300, 0.2, CellState::kFree);
  const PlannerParams p = ramp_params();
  Planner planner(p, VehicleParams{}, RiskParams{});
  VehicleState s{5.0, 30.0, 0.0, 4.5, 4.5};
  const GoalPoint goal{55.0, 30.0};
  double closest_m = 1e9;
  int infeasible = 0;
  for (int cycle = 0; cycle < 80; ++cycle) {
    if (cycle == 10) add_rock(map);  // seen 8.5 m ahead at 4.5 m/s (about 2 s away)
    const PlanStatus st = planner.plan(map, s, goal);
    ASSERT_NE(st, PlanStatus::kBadInput);
    infeasible += st == PlanStatus::kAllInfeasible ? 1 : 0;
    const Trajectory& tr = planner.trajectory();
    if (st == PlanStatus::kOk) {
      for (const auto& pt : tr.points) {
        ASSERT_NE(pt.cell, CellState::kOccupied) << "cycle " << cycle << " t " << pt.t_s;
      }
    }
    const TrajectoryPoint& n = tr.points[1];  // one 0.05 s cycle
    s = VehicleState{n.x_m, n.y_m, n.yaw_rad, n.v_left_mps, n.v_right_mps};
    closest_m = std::min(closest_m, std::hypot(s.x_m - kRockX, s.y_m - kRockY) - kRockR);
  }
  std::printf("rock ahead: end x %.2f y %.2f v %.2f, closest %.2f m, %d infeasible cycles\n", s.x_m,
              s.y_m, 0.5 * (s.v_left_mps + s.v_right_mps), closest_m, infeasible);
  EXPECT_EQ(infeasible, 0);
  EXPECT_GT(closest_m, p.footprint_radius_m - 0.2);  // the footprint, less a cell
}

// As on ramp-sim's hill30: the rock is first a known-free island in unknown
// space (its top taken for ground), then its near face turns occupied 3 m ahead
// and grows 0.2 m deeper each cycle.
TEST(RockAhead, RockRevealedFaceByFaceIsPassedOrStoppedFor) {
  constexpr double kX = 12.0, kY = 30.3, kR = 0.7;
  TerrainMap map = test::flat_map(300, 300, 0.2, CellState::kFree);
  test::paint(
      map, [](double x, double) { return x > 8.0; }, CellState::kUnknown);
  test::paint(
      map, [&](double x, double y) { return std::hypot(x - kX, y - kY) < kR + 0.4; },
      CellState::kFree);
  const PlannerParams p = ramp_params();
  Planner planner(p, VehicleParams{}, RiskParams{});
  VehicleState s{5.0, 30.0, 0.0, 3.0, 3.0};
  const GoalPoint goal{55.0, 30.0};
  double closest_m = 1e9;
  int infeasible = 0, revealed = 0;
  for (int cycle = 0; cycle < 80; ++cycle) {
    const double face_x = kX - kR + 0.2 * revealed;
    if (revealed > 0 || kX - kR - s.x_m < 3.0) {
      ++revealed;
      test::paint(
          map, [&](double x, double y) { return x <= face_x && std::hypot(x - kX, y - kY) < kR; },
          CellState::kOccupied);
    }
    const PlanStatus st = planner.plan(map, s, goal);
    ASSERT_NE(st, PlanStatus::kBadInput);
    infeasible += st == PlanStatus::kAllInfeasible ? 1 : 0;
    const TrajectoryPoint& n = planner.trajectory().points[1];
    s = VehicleState{n.x_m, n.y_m, n.yaw_rad, n.v_left_mps, n.v_right_mps};
    closest_m = std::min(closest_m, std::hypot(s.x_m - kX, s.y_m - kY) - kR);
  }
  std::printf("rock revealed: end x %.2f y %.2f v %.2f, closest %.2f m, %d infeasible cycles\n",
              s.x_m, s.y_m, 0.5 * (s.v_left_mps + s.v_right_mps), closest_m, infeasible);
  EXPECT_EQ(infeasible, 0);
  EXPECT_GT(closest_m, p.footprint_radius_m - 0.2);
}

}  // namespace
}  // namespace ramp::core
