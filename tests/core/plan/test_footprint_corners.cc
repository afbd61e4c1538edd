// The corner circles of the planner's footprint: the distance field PlannerMap
// packs for them, and the rollouts that they make infeasible where the centre
// disc alone would not (a wheel brushing a rock beside the path, a pivot that
// sweeps a corner into a rock).
#include <gtest/gtest.h>

#include <vector>

#include "plan_test_maps.hpp"
#include "ramp/core/plan/planner_map.hpp"

namespace ramp::core {
namespace {

std::uint32_t distance_bits(std::uint32_t cell) { return (cell >> kCellDistShift) & kCellDistMax; }

TEST(PlannerMapDistances, SquaredCellDistanceToTheNearestBlockedCellCapped) {
  TerrainMap map = test::flat_map(20, 20, 0.1, CellState::kFree);
  map.state[map.index(10, 10)] = CellState::kOccupied;
  PlannerParams params;
  params.footprint_radius_m = 0.0;
  params.footprint_corner_radius_m = 0.25;  // 2.5 cells: distances up to 3 cells, cap 4^2
  RiskParams risk;
  PlannerMap pm;
  ASSERT_TRUE(pm.build(map, params, risk));
  const auto at = [&](int col, int row) {
    return pm.cells()[static_cast<std::size_t>(row + 1) * pm.padded_width() + (col + 1)];
  };
  EXPECT_EQ(at(10, 10) & kCellKindMask, static_cast<std::uint32_t>(CellKind::kBlocked));
  EXPECT_EQ(distance_bits(at(10, 10)), 0u);
  EXPECT_EQ(distance_bits(at(11, 10)), 1u);
  EXPECT_EQ(distance_bits(at(11, 11)), 2u);
  EXPECT_EQ(distance_bits(at(12, 11)), 5u);
  EXPECT_EQ(distance_bits(at(10, 7)), 9u);
  EXPECT_EQ(distance_bits(at(13, 12)), 13u);
  EXPECT_EQ(distance_bits(at(14, 10)), 16u);  // 4 cells: the cap
  EXPECT_EQ(distance_bits(at(0, 0)), 16u);    // no blocked cell near: the cap
  // Growth by the centre disc is unchanged: no radius, nothing grown.
  EXPECT_EQ(at(11, 10) & kCellKindMask, static_cast<std::uint32_t>(CellKind::kKnown));
  // The border of the padded grid is "far" too (a corner clamped there is not blocked).
  EXPECT_EQ(distance_bits(pm.cells()[0]), 16u);
}

// A 40 m x 40 m free field at 0.1 m; the robot's centre sits on a cell centre.
struct Field {
  PlannerParams params = test::test_params(64);
  VehicleParams vehicle;
  RiskParams risk;
  TerrainMap map = test::flat_map(400, 400, 0.1, CellState::kFree);

  Field() {
    params.horizon_s = 2.0;  // 40 steps
    params.footprint_radius_m = 0.8;
  }
  void corners(double x_m, double y_m, double radius_m) {
    params.footprint_corner_x_m = x_m;
    params.footprint_corner_y_m = y_m;
    params.footprint_corner_radius_m = radius_m;
  }
  RolloutCost run(double v_left, double v_right, double x0 = 20.05, double y0 = 20.05) {
    Planner planner(params, vehicle, risk);
    std::vector<float> left(planner.steps(), static_cast<float>(v_left));
    std::vector<float> right(planner.steps(), static_cast<float>(v_right));
    return planner.evaluate(map, VehicleState{x0, y0, 0.0, v_left, v_right}, GoalPoint{35.0, 20.0},
                            left.data(), right.data());
  }
};

// Driving straight along +x (1 m/s for 2 s) with a rock cell 0.9 m to the
// left of the path: clear of the 0.8 m centre disc, but within reach of
// wheels 0.56 m out. Their track runs in the row 3 cells from the rock's
// (cell centres 20.65 and 20.95), so a 0.3 m circle reaches it and 0.25 m
// does not.
TEST(FootprintCorners, SideWheelsMeetARockTheCentreDiscPasses) {
  Field f;
  f.map.state[f.map.index(215, 209)] = CellState::kOccupied;  // (21.55, 20.95)
  EXPECT_TRUE(f.run(1.0, 1.0).feasible());
  f.corners(0.5, 0.56, 0.3);
  EXPECT_TRUE((f.run(1.0, 1.0).violations & kViolationBlocked) != 0u);
  f.corners(0.5, 0.56, 0.25);
  EXPECT_TRUE(f.run(1.0, 1.0).feasible());
}

// Pivoting in place beside a rock cell 0.9 m to the left: the centre never
// moves, so the 0.8 m disc passes it; the corners (0.74 m out) sweep past it.
TEST(FootprintCorners, APivotSweepsTheCornersIntoARock) {
  Field f;
  f.map.state[f.map.index(200, 209)] = CellState::kOccupied;  // 0.9 m left of the centre
  EXPECT_TRUE(f.run(-0.5, 0.5).feasible());
  f.corners(0.5, 0.56, 0.3);
  EXPECT_TRUE(f.run(0.0, 0.0).feasible());  // at rest the corners are 0.64 m from it
  // 0.61 rad/s (B_eff 1.65 m): the front-left corner is abeam after 1.2 s.
  EXPECT_TRUE((f.run(-0.5, 0.5).violations & kViolationBlocked) != 0u);
  EXPECT_TRUE(f.run(0.5, -0.5).feasible() == false);  // the rear-left one, turning the other way
}

// Braking for a wall: the front corners, 0.5 m ahead of the centre with a
// 0.3 m circle, reach 0.8 m ahead, like the centre disc; a longer body's
// corners (1.0 m ahead) must stop 0.5 m earlier.
TEST(FootprintCorners, TheFrontCornersMustStopShortOfAWall) {
  Field f;
  f.params.footprint_radius_m = 0.0;
  // 1 m/s for 2 s from x = 20.05: x_T = 22.05 (the wheels cannot brake in the
  // commanded sequence, which holds 1 m/s), then 1 / (2 * 4) = 0.125 m to stop.
  for (int r = 0; r < f.map.height; ++r) f.map.state[f.map.index(231, r)] = CellState::kOccupied;
  f.corners(0.5, 0.32, 0.3);  // the front reaches 22.175 + 0.8 = 22.975; the wall's cells from 23.1
  EXPECT_TRUE(f.run(1.0, 1.0).feasible());
  f.corners(1.0, 0.32, 0.3);  // reaches 23.475: the last states and the braking path meet it
  const RolloutCost r = f.run(1.0, 1.0);
  EXPECT_TRUE((r.violations & kViolationBlocked) != 0u);
  EXPECT_TRUE((r.violations & kViolationNoStop) != 0u);
}

// Backing, the braking path runs behind the robot and its rear wheels lead.
// -1 m/s for 2 s from x = 20.05 ends at 18.05; braking takes 0.5 s of
// reaction and 1 / (2 * 4) m, 0.625 m in all. The rear corner circles' centres
// (0.5 m behind) end the states at 17.55, 9 cells from a wall whose cells
// centre on 16.65, and the braking path at 16.925, within the 0.3 m circle:
// only the rear pair's braking path meets it (the front pair's ends at 17.925).
TEST(FootprintCorners, TheRearCornersMustStopShortOfAWallWhenBacking) {
  Field f;
  f.params.footprint_radius_m = 0.0;
  f.params.stop_reaction_s = 0.5;
  for (int r = 0; r < f.map.height; ++r) f.map.state[f.map.index(166, r)] = CellState::kOccupied;
  f.corners(0.5, 0.32, 0.3);
  const RolloutCost back = f.run(-1.0, -1.0);
  EXPECT_EQ(back.violations & kViolationBlocked, 0u);
  EXPECT_NE(back.violations & kViolationNoStop, 0u);
  // Driving away from it is fine, and so is backing slowly enough to stop.
  EXPECT_TRUE(f.run(1.0, 1.0).feasible());
  EXPECT_TRUE(f.run(-0.4, -0.4).feasible());
}

// A robot that has stopped with a wheel within the margin of a rock (the rock
// cell 0.2 m ahead of its front-left corner circle's centre) may back away or
// stand, but not drive closer: otherwise every rollout would be blocked from
// state 1 and it would stand there for good.
TEST(FootprintCorners, AWheelWithinTheMarginMayBackAwayButNotCloseIn) {
  Field f;
  f.params.footprint_radius_m = 0.0;
  f.corners(0.5, 0.56, 0.3);
  f.map.state[f.map.index(207, 206)] = CellState::kOccupied;  // 0.2 m ahead of (20.55, 20.61)
  const RolloutCost forward = f.run(0.5, 0.5);
  EXPECT_TRUE((forward.violations & kViolationBlocked) != 0u);
  EXPECT_TRUE(f.run(0.0, 0.0).feasible());
  EXPECT_TRUE(f.run(-0.5, -0.5).feasible());
  // Turning the corner into it is closing in too.
  EXPECT_FALSE(f.run(0.5, -0.5).feasible());  // clockwise: the corner swings forward
}

}  // namespace
}  // namespace ramp::core
