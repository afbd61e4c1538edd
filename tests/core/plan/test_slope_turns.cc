// Turning on slopes with the sampler (risk.slope_turn_sampling): where the
// sides may barely differ (risk.slope_max_side_diff_mps on cells of xi >=
// xi_min), samples perturbed on each wheel almost never keep within the bound
// for every state of a climb. Rejected, the feasible samples were those that
// stop short of the slope or stand, and a robot that had come to rest on a
// slope, or reached its foot off the ascent, stood there (docs/planner.md
// "Turning on slopes: projected samples"). Projected, the same noise gives
// samples that climb or back down straight. And where the heading rule holds
// (risk.heading_rule): on every slope cell, or only where the plan climbs.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "plan_test_maps.hpp"

namespace ramp::core {
namespace {

// A 30 m x 30 m field at 0.1 m, all of it one slope: the robot stands on it.
struct SlopeField {
  PlannerParams params;
  VehicleParams vehicle;
  RiskParams risk;
  TerrainMap map = test::flat_map(300, 300, 0.1, CellState::kFree);

  SlopeField(double slope_deg, double ascent_deg, int samples, double horizon_s)
      : params(test::test_params(samples)) {
    params.horizon_s = horizon_s;
    test::paint_slope(
        map, [](double, double) { return true; }, slope_deg * test::kDeg, ascent_deg * test::kDeg);
  }
  // From rest at (x0, 10) with the given yaw, the goal up the slope or behind.
  std::unique_ptr<Planner> plan_from_rest(double yaw_deg, GoalPoint goal, int cycles = 1,
                                          double x0 = 5.05) {
    auto planner = std::make_unique<Planner>(params, vehicle, risk);
    for (int i = 0; i < cycles; ++i) {
      EXPECT_EQ(planner->plan(map, VehicleState{x0, 10.05, yaw_deg * test::kDeg, 0.0, 0.0}, goal),
                PlanStatus::kOk);
    }
    return planner;
  }
  // Straight at 1 m/s from the middle, heading yaw_deg.
  RolloutCost straight(double yaw_deg) {
    Planner planner(params, vehicle, risk);
    std::vector<float> v(planner.steps(), 1.0f);
    return planner.evaluate(map, VehicleState{15.05, 15.05, yaw_deg * test::kDeg, 1.0, 1.0},
                            GoalPoint{28.0, 15.0}, v.data(), v.data());
  }
};

// 30 deg, ascent +x, the sides bound to 0.2 m/s as config/sim.yaml has it.
SlopeField on_a_slope(SlopeTurnSampling sampling) {
  SlopeField f(30.0, 0.0, 1024, 4.0);
  f.risk.slope_max_side_diff_mps = 0.2;
  f.risk.slope_turn_sampling = sampling;
  return f;
}

// Where the heading rule holds (risk.heading_rule): a 20 deg side slope
// rising along +y, the route along +x. The climbing deviation is
// acos(tan 15 / tan 20) = 42.6 deg: a heading within 30 deg of the ascent or
// descent climbs, one 30-42.6 deg off climbs diagonally (forbidden), one
// further off traverses.
SlopeField side_slope(HeadingRule rule) {
  SlopeField f(20.0, 90.0, 256, 2.0);
  f.risk.heading_rule = rule;
  return f;
}

TEST(SlopeTurns, RejectedSamplesLeaveAlmostNothingFeasibleFromRest) {
  SlopeField f = on_a_slope(SlopeTurnSampling::kReject);
  const auto p = f.plan_from_rest(-20.0, GoalPoint{28.0, 8.0});
  EXPECT_LT(p->trajectory().feasible_samples, 1024 / 20);
  EXPECT_GT(p->trajectory().violated_samples[2], 1024 / 2);  // bit 2: heading on slope
}

TEST(SlopeTurns, ProjectedSamplesStayFeasibleAndTheRobotDrivesOnUpTheSlope) {
  for (double yaw_deg : {0.0, -20.0, 25.0}) {
    SlopeField f = on_a_slope(SlopeTurnSampling::kProject);
    const auto p = f.plan_from_rest(yaw_deg, GoalPoint{28.0, 10.0}, 5);
    // At 25 deg off the ascent a sample that turns further at the bound's
    // 4 deg/s leaves the band within the horizon: fewer, still plenty.
    EXPECT_GT(p->trajectory().feasible_samples, yaw_deg > 20.0 ? 1024 / 4 : 1024 / 2) << yaw_deg;
    // After a few cycles the plan drives on up the slope, sides within the bound.
    float v_end = 0.0f;
    for (const auto& pt : p->trajectory().points) {
      EXPECT_LE(std::abs(pt.v_right_mps - pt.v_left_mps), 0.2f + 1e-4f) << yaw_deg;
      v_end = pt.v_mps;
    }
    EXPECT_GT(v_end, 1.0f) << yaw_deg;
    EXPECT_GT(p->trajectory().points.back().x_m, 7.0) << yaw_deg;
  }
}

TEST(SlopeTurns, ProjectedSamplesBackDownTheSlopeToAGoalBehind) {
  SlopeField f = on_a_slope(SlopeTurnSampling::kProject);
  const auto p = f.plan_from_rest(0.0, GoalPoint{8.0, 10.0}, 5, 18.05);
  EXPECT_GT(p->trajectory().feasible_samples, 1024 / 2);
  EXPECT_LT(p->trajectory().points.back().x_m, 17.0);  // backed down, straight
  for (const auto& pt : p->trajectory().points) {
    EXPECT_LE(std::abs(pt.v_right_mps - pt.v_left_mps), 0.2f + 1e-4f);
  }
}

// Outside the band (the ground yawed the robot 40 deg off the ascent) the
// sides are free while the heading closes on the band: the robot turns back.
TEST(SlopeTurns, OutsideTheBandTheRobotMayTurnBackIntoIt) {
  SlopeField f = on_a_slope(SlopeTurnSampling::kProject);
  const auto p = f.plan_from_rest(40.0, GoalPoint{28.0, 10.0}, 5);
  EXPECT_GT(p->trajectory().feasible_samples, 0);
  const float yaw_end = p->trajectory().points.back().yaw_rad;
  EXPECT_LE(std::abs(yaw_end), 30.0f * static_cast<float>(test::kDeg) + 1e-3f);
}

TEST(HeadingRule, TheClimbReadingAllowsATraverseAndForbidsTheDiagonalClimb) {
  SlopeField climb = side_slope(HeadingRule::kClimb);
  EXPECT_TRUE(climb.straight(0.0).feasible());   // along the contour: climbs nothing
  EXPECT_TRUE(climb.straight(40.0).feasible());  // 50 off the ascent: climbs 13.2 deg
  EXPECT_NE(climb.straight(50.0).violations & kViolationHeading, 0u);  // 40 off: 15.6 deg, diagonal
  EXPECT_NE(climb.straight(55.0).violations & kViolationHeading, 0u);  // 35 off: a diagonal climb
  EXPECT_TRUE(climb.straight(70.0).feasible());                        // 20 off: climbing
  SlopeField slope = side_slope(HeadingRule::kSlope);
  EXPECT_NE(slope.straight(0.0).violations & kViolationHeading, 0u);  // literal: no traverse
  EXPECT_TRUE(slope.straight(70.0).feasible());
}

}  // namespace
}  // namespace ramp::core
