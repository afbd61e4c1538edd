// The planner's rules for a crest (issue 12): the braking bound into the
// sensor's shadow (planner.unknown_stop_m over TerrainMap::hidden), the slope
// the robot stands on where the map under it is unknown
// (risk.unknown_slope_reach_m), and the straight share of the sampling noise.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "plan_test_maps.hpp"
#include "ramp/core/plan/planner_map.hpp"

namespace ramp::core {
namespace {

// A 40 m x 20 m field at 0.1 m: known free for x < 25 m, unknown beyond (hidden
// where `hidden`: the plateau behind a crest). The robot drives along +x.
struct Crest {
  PlannerParams params = test::test_params(256);
  VehicleParams vehicle;
  RiskParams risk;
  TerrainMap map = test::flat_map(400, 200, 0.1, CellState::kFree);

  explicit Crest(bool hidden) {
    params.horizon_s = 2.0;  // 40 steps
    params.stop_reaction_s = 0.3;
    params.unknown_stop_m = 1.0;
    test::paint(
        map, [](double x, double) { return x >= 25.0; }, CellState::kUnknown);
    for (int r = 0; r < map.height; ++r) {
      for (int c = 250; c < map.width; ++c) map.hidden[map.index(c, r)] = hidden ? 1 : 0;
    }
  }
  // Both wheels at v for the whole horizon from (x0, 10.05).
  RolloutCost run(double v_left, double v_right, double x0) {
    Planner planner(params, vehicle, risk);
    std::vector<float> left(planner.steps(), static_cast<float>(v_left));
    std::vector<float> right(planner.steps(), static_cast<float>(v_right));
    return planner.evaluate(map, VehicleState{x0, 10.05, 0.0, v_left, v_right},
                            GoalPoint{39.0, 10.0}, left.data(), right.data());
  }
};

TEST(PlannerMapHidden, HiddenUnknownCellsCarryTheBitWhereUnknownIsCosted) {
  Crest f(true);
  PlannerMap pm;
  const auto at = [&](int col, int row) {
    return pm.cells()[static_cast<std::size_t>(row + 1) * pm.padded_width() + (col + 1)];
  };
  ASSERT_TRUE(pm.build(f.map, f.params, f.risk));
  EXPECT_NE(at(300, 100) & kCellHiddenBit, 0u);
  EXPECT_EQ(at(100, 100) & kCellHiddenBit, 0u);  // known free
  f.params.unknown_space = UnknownSpace::kFree;  // P1: unknown is free, nothing hidden
  ASSERT_TRUE(pm.build(f.map, f.params, f.risk));
  EXPECT_EQ(at(300, 100) & kCellHiddenBit, 0u);
}

// 3 m/s (braking 0.9 + 9 / 8 = 2.0 m) and 1.2 m/s (0.36 + 0.18 = 0.54 m): the
// braking path may end at most 1 m into the shadow.
TEST(UnknownStop, BrakingMayReachOnlyUnknownStopIntoTheShadow) {
  Crest hidden(true);
  EXPECT_TRUE(hidden.run(3.0, 3.0, 16.0).feasible());   // x_T 22: stops at 24.0, short of it
  const RolloutCost fast = hidden.run(3.0, 3.0, 18.5);  // x_T 24.5: would stop 1.5 m in
  EXPECT_NE(fast.violations & kViolationNoStop, 0u);
  EXPECT_TRUE(hidden.run(1.2, 1.2, 24.0).feasible());  // slow enough to drive in
  // Unknown but not hidden (gaps between rings): no bound.
  Crest open(false);
  EXPECT_TRUE(open.run(3.0, 3.0, 18.5).feasible());
  // Off.
  hidden.params.unknown_stop_m = 0.0;
  EXPECT_TRUE(hidden.run(3.0, 3.0, 18.5).feasible());
}

// The robot at a crest: the cells under it unknown, a slope cell (30 deg, ascent
// +x) 0.6 m behind it. A pivot there slid the simulated body down the slope.
struct StandingAtTheCrest : Crest {
  StandingAtTheCrest() : Crest(false) {
    params.unknown_stop_m = 0.0;
    risk.slope_max_side_diff_mps = 0.2;
    test::paint_slope(
        map, [](double x, double) { return x < 25.0; }, 30.0 * test::kDeg, 0.0);
    risk.unknown_slope_reach_m = 1.5;
  }
  RolloutCost at_crest(double v_left, double v_right) { return run(v_left, v_right, 25.6); }
};

TEST(UnknownSlope, NoPivotOnUnknownGroundNextToTheSlope) {
  StandingAtTheCrest f;
  f.risk.unknown_slope_rule = UnknownSlopeRule::kNoPivot;
  EXPECT_NE(f.at_crest(-0.5, 0.5).violations & kViolationHeading, 0u);
  EXPECT_TRUE(f.at_crest(0.6, 1.0).feasible());  // an arc forward is allowed
  EXPECT_TRUE(f.at_crest(0.5, 0.5).feasible());
  f.risk.unknown_slope_reach_m = 0.0;  // off: unknown cells constrain nothing
  EXPECT_TRUE(f.at_crest(-0.5, 0.5).feasible());
}

TEST(UnknownSlope, TheHeadingRuleTakesTheSlopesConstraints) {
  StandingAtTheCrest f;
  f.risk.unknown_slope_rule = UnknownSlopeRule::kHeading;
  f.risk.slope_turn_sampling = SlopeTurnSampling::kReject;  // the bound as a state constraint
  EXPECT_NE(f.at_crest(0.6, 1.0).violations & kViolationHeading, 0u);  // sides 0.4 apart
  EXPECT_TRUE(f.at_crest(0.5, 0.5).feasible());
  EXPECT_TRUE(f.at_crest(-0.5, -0.5).feasible());  // straight back down
}

// Standing on a 30 deg slope facing up it, the sides may differ by 0.05 m/s:
// wheels perturbed each on their own almost never stay within that, so the
// planner finds few feasible samples; a share driven straight does.
TEST(StraightNoise, AStraightShareKeepsSamplesFeasibleWhereTheSidesMayNotDiffer) {
  auto feasible = [](double share) {
    PlannerParams p = test::test_params(1024);
    p.straight_noise_share = share;
    p.horizon_s = 4.0;
    VehicleParams vehicle;
    RiskParams risk;
    risk.slope_max_side_diff_mps = 0.05;
    risk.slope_turn_sampling = SlopeTurnSampling::kReject;  // the share's own effect
    TerrainMap map = test::flat_map(300, 100, 0.1, CellState::kFree);
    test::paint_slope(
        map, [](double, double) { return true; }, 30.0 * test::kDeg, 0.0);
    Planner planner(p, vehicle, risk);
    EXPECT_EQ(planner.plan(map, VehicleState{5.05, 5.05, 0.0, 0.0, 0.0}, GoalPoint{28.0, 5.0}),
              PlanStatus::kOk);
    return planner.trajectory().feasible_samples;
  };
  const int independent = feasible(0.0), straight = feasible(0.25);
  EXPECT_LT(independent, 1024 / 20);  // measured 8
  EXPECT_GE(straight, 1024 / 5);      // measured 262: the 256 straight ones, and a few
}

}  // namespace
}  // namespace ramp::core
