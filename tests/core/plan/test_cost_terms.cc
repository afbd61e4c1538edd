// Equation (1), the min-time baseline and the risk constraints against
// hand-computed values on constructed straight-line and turning trajectories.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "plan_test_maps.hpp"

namespace ramp::core {
namespace {

using test::kDeg;

// A 40 m x 2 m corridor at 0.1 m, the robot at x = x0 in the middle row,
// driving along +x at a constant speed: state t sits in column floor(x_t / 0.1).
struct Corridor {
  PlannerParams params = test::test_params(64);
  VehicleParams vehicle;
  RiskParams risk;
  TerrainMap map = test::flat_map(400, 20, 0.1, CellState::kFree);
  double y0 = 1.05;

  // The RampCost / MinTimeCost tests check equation (1) as printed; the
  // other readings have their own tests below.
  explicit Corridor(CostReading reading = CostReading::kLiteral) {
    params.horizon_s = 2.0;           // 40 steps
    params.footprint_radius_m = 0.0;  // point robot: cells are exactly where they are painted
    params.reading = reading;
  }

  RolloutCost run(double speed, double x0 = 0.05, double yaw = 0.0, GoalPoint goal = {30.0, 1.05},
                  double v_left = NAN, double v_right = NAN) {
    Planner planner(params, vehicle, risk);
    const double vl = std::isnan(v_left) ? speed : v_left;
    const double vr = std::isnan(v_right) ? speed : v_right;
    std::vector<float> left(planner.steps(), static_cast<float>(vl));
    std::vector<float> right(planner.steps(), static_cast<float>(vr));
    return planner.evaluate(map, VehicleState{x0, y0, yaw, vl, vr}, goal, left.data(),
                            right.data());
  }
  // Unknown states 10..14 before the goal is reached (radius 0.25 m, at state
  // 18: TTR = 0.9 s), 20..24 after it.
  RolloutCost run_goal_reached_at_0_9_s() {
    params.goal_radius_m = 0.25;
    unknown_columns(10, 14);
    unknown_columns(20, 24);
    return run(2.0, 0.05, 0.0, GoalPoint{2.05, 1.05});
  }
  // States 10..14 unknown (t_1 = 0.5 s, t'_1 = 0.75 s), 2 m/s, goal not reached.
  RolloutCost run_stretch_at_0_5_s() {
    unknown_columns(10, 14);
    return run(2.0);
  }
  void unknown_columns(int first, int last) {
    for (int r = 0; r < map.height; ++r) {
      for (int c = first; c <= last; ++c) map.state[map.index(c, r)] = CellState::kUnknown;
    }
  }
};

double rel(double expected) { return 1e-4 * std::abs(expected) + 1e-3; }

TEST(RampCost, NoTransitionLeavesOnlyTheTimeToReachTerm) {
  Corridor c;
  const RolloutCost r = c.run(2.0);
  ASSERT_TRUE(r.feasible());
  EXPECT_EQ(r.transitions, 0);
  EXPECT_FLOAT_EQ(r.transition_term, 0.0f);
  EXPECT_FLOAT_EQ(r.unknown_speed_term, 0.0f);
  // TTR = T = 2 s; x_T = 4.05, phi = (25.95 / 0.1)^2 = 67340.25.
  const double expected = 0.99 * (50.0 * 4.0 + 67340.25);
  EXPECT_NEAR(r.time_to_reach_term, expected, rel(expected));
  EXPECT_NEAR(r.total, expected, rel(expected));
  EXPECT_FALSE(r.reaches_goal);
  EXPECT_FLOAT_EQ(r.time_to_reach_s, 2.0f);
}

TEST(RampCost, OneTransition) {
  Corridor c;
  c.unknown_columns(10, 14);  // states 10..14 unknown: t_1 = 0.5 s, t'_1 = 0.75 s
  const RolloutCost r = c.run(2.0);
  ASSERT_TRUE(r.feasible());
  EXPECT_EQ(r.transitions, 1);
  // (1 - beta) / 1 * [gamma (0.5 - 0)^2 + phi(x_10)], phi(x_10) = (28.95 / 0.1)^2.
  EXPECT_NEAR(r.transition_term, 0.01 * (50.0 * 0.25 + 83810.25), rel(838.2275));
  EXPECT_NEAR(r.time_to_reach_term, 0.99 * (200.0 + 67340.25), rel(66864.8475));
  // alpha * (5 states x 2 m/s) / (f (t'_1 - t_1) = 5 steps).
  EXPECT_NEAR(r.unknown_speed_term, 60.0 * 2.0, 1e-3);
  EXPECT_NEAR(r.total, 838.2275 + 66864.8475 + 120.0, rel(67823.075));
}

TEST(RampCost, TwoTransitions) {
  Corridor c;
  c.unknown_columns(10, 14);
  c.unknown_columns(20, 24);  // t_2 = 1.0 s after t'_1 = 0.75 s
  const RolloutCost r = c.run(2.0);
  ASSERT_TRUE(r.feasible());
  EXPECT_EQ(r.transitions, 2);
  const double sum = 50.0 * 0.25 + 83810.25 + 50.0 * 0.25 * 0.25 + 78120.25;
  EXPECT_NEAR(r.transition_term, 0.01 / 2.0 * sum, rel(0.005 * sum));
  EXPECT_NEAR(r.unknown_speed_term, 60.0 * 20.0 / 10.0, 1e-3);
}

TEST(RampCost, UnknownStretchOpenAtTheHorizonClosesAtT) {
  Corridor c;
  c.unknown_columns(30, 399);  // states 30..40 unknown: t'_1 = T, 10 steps
  const RolloutCost r = c.run(2.0);
  EXPECT_EQ(r.transitions, 1);
  EXPECT_NEAR(r.unknown_speed_term, 60.0 * (11 * 2.0) / 10.0, 1e-3);
}

TEST(RampCost, StartingInUnknownIsATransitionAtZero) {
  Corridor c;
  c.unknown_columns(0, 4);  // states 0..4 unknown
  const RolloutCost r = c.run(2.0);
  EXPECT_EQ(r.transitions, 1);
  // gamma (0 - 0)^2 + phi(x_0), phi(x_0) = (29.95 / 0.1)^2.
  EXPECT_NEAR(r.transition_term, 0.01 * 89700.25, rel(897.0025));
  EXPECT_NEAR(r.unknown_speed_term, 60.0 * 2.0, 1e-3);
}

TEST(RampCost, GoalReachedBeforeTheHorizon) {
  Corridor c;
  c.params.goal_radius_m = 0.25;
  c.unknown_columns(10, 14);  // before TTR
  c.unknown_columns(20, 24);  // after TTR: counts in m, not in the sums
  const RolloutCost r = c.run(2.0, 0.05, 0.0, GoalPoint{2.05, 1.05});
  ASSERT_TRUE(r.feasible());
  EXPECT_TRUE(r.reaches_goal);
  // First state within 0.25 m: t = 18 (x = 1.85, d = 0.2): TTR = 0.9 s, phi = 4.
  EXPECT_NEAR(r.time_to_reach_s, 0.9, 1e-5);
  EXPECT_NEAR(r.time_to_reach_term, 0.99 * (50.0 * 0.81 + 4.0), 1e-3);
  EXPECT_EQ(r.transitions, 2);
  // Only t_1 = 0.5 <= TTR contributes: phi(x_10) = (1.0 / 0.1)^2 = 100.
  EXPECT_NEAR(r.transition_term, 0.01 / 2.0 * (12.5 + 100.0), 1e-4);
  // Speeds of states 10..14 only, over both stretches' 10 steps.
  EXPECT_NEAR(r.unknown_speed_term, 60.0 * 10.0 / 10.0, 1e-3);
}

TEST(RampCost, SlowerInUnknownCostsLess) {
  Corridor c;
  c.unknown_columns(10, 14);  // x in [1.0, 1.5)
  // 1 m/s from x0 = 0.025: states 20..29 are unknown, 10 states of 1 m/s over 10 steps.
  const RolloutCost slow = c.run(1.0, 0.025);
  EXPECT_NEAR(slow.unknown_speed_term, 60.0 * 1.0, 1e-3);
  const RolloutCost fast = c.run(2.0);
  EXPECT_NEAR(fast.unknown_speed_term, 60.0 * 2.0, 1e-3);
}

TEST(MinTimeCost, FixedHorizonTimeToReachPlusCostToGoFromTheEnd) {
  Corridor c;
  c.params.cost = CostKind::kMinTime;
  c.params.unknown_space = UnknownSpace::kFree;
  c.unknown_columns(10, 14);
  const RolloutCost r = c.run(2.0);
  ASSERT_TRUE(r.feasible());
  EXPECT_EQ(r.transitions, 0);
  EXPECT_NEAR(r.total, 50.0 * 4.0 + 67340.25, rel(67540.25));
  c.params.goal_radius_m = 0.25;
  // Reaches at 0.9 s, then drives on to x_T = 4.05: phi(x_T) = (2.0 / 0.1)^2 = 400.
  const RolloutCost g = c.run(2.0, 0.05, 0.0, GoalPoint{2.05, 1.05});
  EXPECT_NEAR(g.total, 50.0 * 0.81 + 400.0, 1e-2);
}

// The other readings of equation (1) (docs/planner.md), on the same straight
// 2 m/s runs: x_t = 0.05 + 0.1 t, goal at x = 30.05, T = 2 s (40 steps), so
// d(x_T) = 25.95 m and time-to-go phi(x_T) = 25.95 / 0.1 = 259.5.
TEST(ReadingTimeToGo, PhiIsTheDistanceOverSDefault) {
  Corridor c(CostReading::kTimeToGo);
  const RolloutCost r = c.run_stretch_at_0_5_s();
  ASSERT_TRUE(r.feasible());
  // (1 - beta) [gamma 0.5^2 + 28.95 / 0.1] = 0.01 * (12.5 + 289.5).
  EXPECT_NEAR(r.transition_term, 3.02, 1e-3);
  EXPECT_NEAR(r.time_to_reach_term, 0.99 * (200.0 + 259.5), 1e-2);  // 454.905
  EXPECT_NEAR(r.unknown_speed_term, 60.0 * 2.0, 1e-3);              // as printed
}

TEST(ReadingTimeToGo, MinTimeBaselineUsesTheSamePhi) {
  Corridor c(CostReading::kTimeToGo);
  c.params.cost = CostKind::kMinTime;
  c.params.unknown_space = UnknownSpace::kFree;
  EXPECT_NEAR(c.run(2.0).total, 200.0 + 259.5, 1e-2);
}

// Goal reached at TTR = 0.9 s (state 18); unknown states 10..14 before it,
// 20..24 after it. Cut at TTR, the denominator counts only states 10..14.
TEST(ReadingLiteralTtr, DenominatorCountsUnknownTimeUpToTtrOnly) {
  Corridor c(CostReading::kLiteralTtr);
  const RolloutCost r = c.run_goal_reached_at_0_9_s();
  ASSERT_TRUE(r.reaches_goal);
  EXPECT_NEAR(r.unknown_speed_term, 60.0 * 10.0 / 5.0, 1e-3);  // printed: 60 * 10 / 10
  EXPECT_NEAR(r.time_to_reach_term, 0.99 * (50.0 * 0.81 + 4.0), 1e-3);
  EXPECT_NEAR(r.transition_term, 0.01 / 2.0 * (12.5 + 100.0), 1e-4);
}

TEST(ReadingTimeToGoTtr, BothChanges) {
  Corridor c(CostReading::kTimeToGoTtr);
  const RolloutCost r = c.run_goal_reached_at_0_9_s();
  ASSERT_TRUE(r.reaches_goal);
  // phi(x_TTR) = 0.2 / 0.1 = 2; phi(x_10) = 1.0 / 0.1 = 10.
  EXPECT_NEAR(r.time_to_reach_term, 0.99 * (40.5 + 2.0), 1e-3);
  EXPECT_NEAR(r.transition_term, 0.01 / 2.0 * (12.5 + 10.0), 1e-4);
  EXPECT_NEAR(r.unknown_speed_term, 60.0 * 10.0 / 5.0, 1e-3);
}

// Shipped: time-to-go phi; speeds in unknown squared over the speed limit
// (5 m/s): 2 m/s counts 4 / 5 = 0.8; the mean over at most T / 2 (20 steps).
TEST(ReadingSpeedSquared, ShortStretchIsAMeanOfSquaredSpeeds) {
  Corridor c(CostReading::kSpeedSquared);
  c.unknown_columns(10, 14);  // 5 states
  const RolloutCost r = c.run(2.0);
  ASSERT_TRUE(r.feasible());
  EXPECT_NEAR(r.unknown_speed_term, 60.0 * 0.8, 1e-3);
  EXPECT_NEAR(r.transition_term, 3.02, 1e-3);  // as for time_to_go
  EXPECT_NEAR(r.time_to_reach_term, 454.905, 1e-2);
  // 1 m/s (from x0 = 0.025: states 20..29 unknown): 60 * 1 / 5, a quarter of 2 m/s's.
  EXPECT_NEAR(c.run(1.0, 0.025).unknown_speed_term, 60.0 * 0.2, 1e-3);
}

TEST(ReadingSpeedSquared, LongStretchIsPricedPerSecondOverHalfTheHorizon) {
  Corridor c(CostReading::kSpeedSquared);
  c.unknown_columns(10, 399);  // states 10..40: 31 states, more than T / 2 = 20 steps
  const RolloutCost r = c.run(2.0);
  EXPECT_NEAR(r.unknown_speed_term, 60.0 * 31.0 * 0.8 / 20.0, 1e-3);  // 74.4
}

TEST(ReadingSpeedSquared, KnownOnlyRolloutPaysForItsKnownStretch) {
  Corridor c(CostReading::kSpeedSquared);
  const RolloutCost r = c.run(2.0);
  EXPECT_EQ(r.transitions, 0);
  // m = 0: one known stretch [0, TTR]: (1 - beta) (gamma T^2 + phi(x_T)).
  EXPECT_NEAR(r.transition_term, 0.01 * 459.5, 1e-3);
  EXPECT_FLOAT_EQ(r.unknown_speed_term, 0.0f);
  // So with no unknown space the cost is the min-time baseline's, gamma T^2 + phi(x_T).
  EXPECT_NEAR(r.total, 459.5, 1e-2);
}

TEST(ReadingSpeedSquared, GoalReachedCutsAtTtr) {
  Corridor c(CostReading::kSpeedSquared);
  const RolloutCost r = c.run_goal_reached_at_0_9_s();
  ASSERT_TRUE(r.reaches_goal);
  EXPECT_NEAR(r.unknown_speed_term, 60.0 * 5.0 * 0.8 / 5.0, 1e-3);
  EXPECT_NEAR(r.time_to_reach_term, 0.99 * 42.5, 1e-3);
}

// Shipped: speed_squared with TTR priced gamma TTR instead of gamma TTR^2.
// The known stretches of the first term stay squared.
TEST(ReadingLinearTtr, NotReachedPaysGammaTPlusPhi) {
  Corridor c(CostReading::kLinearTtr);
  const RolloutCost r = c.run_stretch_at_0_5_s();
  ASSERT_TRUE(r.feasible());
  // beta (gamma T + phi(x_T)) = 0.99 (50 * 2 + 259.5).
  EXPECT_NEAR(r.time_to_reach_term, 355.905, 1e-2);
  // (1 - beta) [gamma 0.5^2 + 28.95 / 0.1]: squared, as for speed_squared.
  EXPECT_NEAR(r.transition_term, 3.02, 1e-3);
  EXPECT_NEAR(r.unknown_speed_term, 60.0 * 0.8, 1e-3);  // 2 m/s: 4 / 5
  EXPECT_NEAR(r.total, 355.905 + 3.02 + 48.0, 2e-2);
}

TEST(ReadingLinearTtr, KnownOnlyRolloutKeepsItsSquaredKnownStretch) {
  Corridor c(CostReading::kLinearTtr);
  const RolloutCost r = c.run(2.0);
  EXPECT_EQ(r.transitions, 0);
  // (1 - beta) (gamma T^2 + phi(x_T)) = 0.01 (200 + 259.5).
  EXPECT_NEAR(r.transition_term, 4.595, 1e-3);
  EXPECT_NEAR(r.time_to_reach_term, 355.905, 1e-2);
}

TEST(ReadingLinearTtr, GoalReachedPaysGammaTtr) {
  Corridor c(CostReading::kLinearTtr);
  const RolloutCost r = c.run_goal_reached_at_0_9_s();
  ASSERT_TRUE(r.reaches_goal);
  // beta (gamma TTR + phi(x_TTR)) = 0.99 (50 * 0.9 + 0.2 / 0.1) = 0.99 * 47.
  EXPECT_NEAR(r.time_to_reach_term, 46.53, 1e-3);
  // t_1 = 0.5 <= TTR only: 0.01 / 2 [50 * 0.25 + 1.0 / 0.1].
  EXPECT_NEAR(r.transition_term, 0.1125, 1e-4);
  // States 10..14 at 2 m/s, cut at TTR: the mean of 4 / 5.
  EXPECT_NEAR(r.unknown_speed_term, 48.0, 1e-3);
}

TEST(ReadingLinearTtr, MinTimeBaselineUsesTheSameTtrPriceAndPhi) {
  Corridor c(CostReading::kLinearTtr);
  c.params.cost = CostKind::kMinTime;
  c.params.unknown_space = UnknownSpace::kFree;
  EXPECT_NEAR(c.run(2.0).total, 50.0 * 2.0 + 259.5, 1e-2);
  c.params.goal_radius_m = 0.25;
  // Reaches at 0.9 s, ends at x_T = 4.05: gamma 0.9 + |2.05 - 4.05| / 0.1.
  EXPECT_NEAR(c.run(2.0, 0.05, 0.0, GoalPoint{2.05, 1.05}).total, 45.0 + 20.0, 1e-2);
}

// known_ttr: linear_ttr, but a rollout that reaches the goal through unknown
// space is priced as one that does not reach it (TTR = T, phi at x_T, every
// unknown state in the third term), so the time it saves there is worth only
// its progress (docs/planner.md "The goal within reach").
TEST(ReadingKnownTtr, GoalReachedThroughUnknownSpaceIsNotReached) {
  Corridor c(CostReading::kKnownTtr);
  const RolloutCost r = c.run_goal_reached_at_0_9_s();
  ASSERT_TRUE(r.feasible());
  EXPECT_FALSE(r.reaches_goal);
  EXPECT_FLOAT_EQ(r.time_to_reach_s, 2.0f);
  EXPECT_EQ(r.transitions, 2);
  // beta (gamma T + phi(x_T)): x_T = 4.05, 2.0 m past the goal: 0.99 (100 + 20).
  EXPECT_NEAR(r.time_to_reach_term, 118.8, 1e-2);
  // (1 - beta) / 2 [gamma 0.5^2 + 1.0 / 0.1 + gamma (1.0 - 0.75)^2 + 0 / 0.1]: both t_i <= T.
  EXPECT_NEAR(r.transition_term, 0.128125, 1e-4);
  // States 10..14 and 20..24 at 2 m/s, none cut: the mean of 4 / 5 over 10 states.
  EXPECT_NEAR(r.unknown_speed_term, 48.0, 1e-3);
}

// A goal reached before any unknown state is reached as with linear_ttr,
// term for term.
TEST(ReadingKnownTtr, GoalReachedThroughKnownSpaceIsAsLinearTtr) {
  const auto reached_before_unknown = [](CostReading reading) {
    Corridor c(reading);
    c.params.goal_radius_m = 0.25;
    c.unknown_columns(20, 24);
    return c.run(2.0, 0.05, 0.0, GoalPoint{2.05, 1.05});
  };
  const RolloutCost known = reached_before_unknown(CostReading::kKnownTtr);
  const RolloutCost linear = reached_before_unknown(CostReading::kLinearTtr);
  ASSERT_TRUE(known.reaches_goal);
  EXPECT_FLOAT_EQ(known.time_to_reach_s, 0.9f);
  EXPECT_FLOAT_EQ(known.total, linear.total);
  EXPECT_FLOAT_EQ(known.time_to_reach_term, linear.time_to_reach_term);
  EXPECT_FLOAT_EQ(known.transition_term, linear.transition_term);
  EXPECT_FLOAT_EQ(known.unknown_speed_term, 0.0f);  // its unknown states come after TTR
}

// Bad input is reported as such (status), not as a blocked rollout.
TEST(Evaluate, BadInputIsAStatusNotAViolation) {
  Corridor c(CostReading::kLinearTtr);
  Planner planner(c.params, c.vehicle, c.risk);
  std::vector<float> u(planner.steps(), 1.0f);
  const auto check = [](const RolloutCost& r) {
    EXPECT_EQ(r.status, PlanStatus::kBadInput);
    EXPECT_EQ(r.violations, 0u);
    EXPECT_FALSE(r.feasible());
    EXPECT_EQ(r.total, INFINITY);
  };
  const VehicleState ok{1.0, 1.05, 0.0, 1.0, 1.0};
  const GoalPoint goal{30.0, 1.05};
  check(planner.evaluate(c.map, VehicleState{NAN, 1.05, 0.0, 1.0, 1.0}, goal, u.data(), u.data()));
  check(planner.evaluate(c.map, ok, GoalPoint{1.0, NAN}, u.data(), u.data()));
  check(planner.evaluate(c.map, ok, goal, nullptr, u.data()));
  check(planner.evaluate(TerrainMap{}, ok, goal, u.data(), u.data()));
  // The same planner still costs good input, and a blocked rollout is a violation.
  const RolloutCost good = planner.evaluate(c.map, ok, goal, u.data(), u.data());
  EXPECT_EQ(good.status, PlanStatus::kOk);
  EXPECT_TRUE(good.feasible());
  TerrainMap wall = c.map;
  for (int r = 0; r < wall.height; ++r) wall.state[wall.index(15, r)] = CellState::kOccupied;
  const RolloutCost blocked = planner.evaluate(wall, ok, goal, u.data(), u.data());
  EXPECT_EQ(blocked.status, PlanStatus::kOk);
  EXPECT_EQ(blocked.violations & kViolationBlocked, kViolationBlocked);
}

TEST(MinTimeCost, ImpenetrableUnknownIsInfeasible) {
  Corridor c;
  c.params.cost = CostKind::kMinTime;
  c.params.unknown_space = UnknownSpace::kImpenetrable;
  c.unknown_columns(10, 14);
  const RolloutCost r = c.run(2.0);
  EXPECT_FALSE(r.feasible());
  // Driving into it: also no stop short of it on the way (the stop probes along the rollout).
  EXPECT_EQ(r.violations, kViolationBlocked | kViolationNoStop);
  EXPECT_TRUE(std::isinf(r.total));
}

TEST(HardConstraints, OccupiedCellIsInfeasibleButTheStartCellIsNotJudged) {
  Corridor c;
  c.map.state[c.map.index(20, 10)] = CellState::kOccupied;
  // On the path: driven into, and (probed along the rollout) no stop short of it.
  EXPECT_EQ(c.run(2.0).violations, kViolationBlocked | kViolationNoStop);
  Corridor s;
  s.map.state[s.map.index(0, 10)] = CellState::kOccupied;  // under the robot now
  EXPECT_TRUE(s.run(2.0).feasible());
}

TEST(RiskConstraints, SteepSlope) {
  Corridor c;
  test::paint_slope(
      c.map, [](double, double) { return true; }, 44.5 * kDeg, 0.0);
  EXPECT_TRUE(c.run(2.0).feasible());
  test::paint_slope(
      c.map, [](double, double) { return true; }, 45.5 * kDeg, 0.0);
  // Too steep everywhere: also nowhere to brake (kViolationNoStop).
  EXPECT_EQ(c.run(2.0).violations, kViolationTooSteep | kViolationNoStop);
  c.params.risk_constraints = false;
  EXPECT_TRUE(c.run(2.0).feasible());
}

TEST(RiskConstraints, HeadingOnSlope) {
  Corridor c;
  c.map = test::flat_map(400, 400, 0.1, CellState::kFree);  // room to drive any way from (20, 20)
  c.y0 = 20.0;
  // 20 deg slope ascending along +x. Drive straight at yaw 29.5 / 30.5 deg.
  test::paint_slope(
      c.map, [](double, double) { return true; }, 20.0 * kDeg, 0.0);
  EXPECT_TRUE(c.run(2.0, 20.0, 29.5 * kDeg).feasible());
  EXPECT_EQ(c.run(2.0, 20.0, 30.5 * kDeg).violations, kViolationHeading);
  EXPECT_TRUE(c.run(2.0, 20.0, -29.5 * kDeg).feasible());
  // Descent counts like ascent: theta = |yaw - pi - Yaw(grad)|.
  EXPECT_TRUE(c.run(2.0, 20.0, (180.0 - 29.5) * kDeg).feasible());
  EXPECT_EQ(c.run(2.0, 20.0, (180.0 - 30.5) * kDeg).violations, kViolationHeading);
  // Ascent stored as -170 deg: the same line as +10 deg.
  test::paint_slope(
      c.map, [](double, double) { return true; }, 20.0 * kDeg, -170.0 * kDeg);
  EXPECT_TRUE(c.run(2.0, 20.0, 39.5 * kDeg).feasible());
  EXPECT_EQ(c.run(2.0, 20.0, 40.5 * kDeg).violations, kViolationHeading);
}

TEST(HardConstraints, BlockedCellsGrowByTheFootprintRadius) {
  Corridor c;
  c.map.state[c.map.index(30, 13)] = CellState::kOccupied;  // 3 cells beside the path
  EXPECT_TRUE(c.run(2.0).feasible());
  c.params.footprint_radius_m = 0.25;  // 2 cells
  EXPECT_TRUE(c.run(2.0).feasible());
  c.params.footprint_radius_m = 0.3;  // 3 cells
  EXPECT_EQ(c.run(2.0).violations, kViolationBlocked | kViolationNoStop);
}

TEST(HardConstraints, HorizonMustEndWhereTheRobotCanStop) {
  Corridor c;
  // 2 m/s at x_T = 4.05: braking takes 4 / (2 * 4) = 0.5 m, to x = 4.55 (column 45).
  for (int r = 0; r < c.map.height; ++r) c.map.state[c.map.index(45, r)] = CellState::kOccupied;
  EXPECT_EQ(c.run(2.0).violations, kViolationNoStop);
  Corridor far;
  for (int r = 0; r < far.map.height; ++r)
    far.map.state[far.map.index(46, r)] = CellState::kOccupied;
  EXPECT_TRUE(far.run(2.0).feasible());
}

// The braking path starts stop_reaction_s after the probed state, at its
// speed: 2 m/s from x_T = 4.05 with 0.25 s is 0.5 m + 0.5 m, to x = 5.05
// (column 50), past the wall at column 50 that braking at once stops short of.
TEST(HardConstraints, StopPathStartsAfterTheReactionTime) {
  Corridor c;
  for (int r = 0; r < c.map.height; ++r) c.map.state[c.map.index(50, r)] = CellState::kOccupied;
  EXPECT_TRUE(c.run(2.0).feasible());
  c.params.stop_reaction_s = 0.25;
  EXPECT_EQ(c.run(2.0).violations, kViolationNoStop);
  Corridor far;
  far.params.stop_reaction_s = 0.25;
  for (int r = 0; r < far.map.height; ++r)
    far.map.state[far.map.index(51, r)] = CellState::kOccupied;
  EXPECT_TRUE(far.run(2.0).feasible());
}

TEST(RiskConstraints, HeadingOnlyFromXiMin) {
  Corridor c;
  c.risk.heading_rule = HeadingRule::kSlope;  // the literal reading: every cell of xi >= xi_min
  test::paint_slope(
      c.map, [](double, double) { return true; }, 14.5 * kDeg, 0.0);
  EXPECT_TRUE(c.run(2.0, 20.0, 60.0 * kDeg).feasible());
  test::paint_slope(
      c.map, [](double, double) { return true; }, 15.5 * kDeg, 0.0);
  EXPECT_EQ(c.run(2.0, 20.0, 60.0 * kDeg).violations, kViolationHeading);
  // The climb reading: 60 deg off the ascent of 15.5 deg climbs 7.9 deg, a traverse.
  c.risk.heading_rule = HeadingRule::kClimb;
  EXPECT_TRUE(c.run(2.0, 20.0, 60.0 * kDeg).feasible());
}

// A free 40 m x 40 m map, all of it a 30 deg slope rising along +x; the robot
// at y = 20 m, the goal 30 m up the slope. The side-speed bound as a state
// constraint (reject): these tests judge given sequences against the rule;
// projected sampling, which moves the commands onto it, is test_slope_turns.cc.
Corridor on_the_slope() {
  Corridor c;
  c.map = test::flat_map(400, 400, 0.1, CellState::kFree);
  c.risk.slope_turn_sampling = SlopeTurnSampling::kReject;
  c.y0 = 20.0;
  test::paint_slope(
      c.map, [](double, double) { return true; }, 30.0 * kDeg, 0.0);
  return c;
}

// Turning on slopes as the paper's text reads it (risk.slope_max_side_diff_mps):
// where xi >= xi_min the sides may differ by at most the bound, within the
// heading band or not; below xi_min, or with the bound 0, a turn is free.
TEST(RiskConstraints, SidesApartOnSlope) {
  Corridor c = on_the_slope();
  const GoalPoint goal{30.0, 20.0};
  // A gentle curve from -15 deg: omega = 0.5 / (1.5 * 1.1) turns it to +19 deg
  // in the 2 s horizon, within lambda2 all the way.
  const double yaw0 = -15.0 * kDeg;
  EXPECT_TRUE(c.run(0.0, 20.0, yaw0, goal, 1.75, 2.25).feasible());  // off: lambda2 alone
  c.risk.slope_max_side_diff_mps = 0.4;
  EXPECT_EQ(c.run(0.0, 20.0, yaw0, goal, 1.75, 2.25).violations, kViolationHeading);
  EXPECT_TRUE(c.run(0.0, 20.0, yaw0, goal, 1.85, 2.15).feasible());  // 0.3 apart
  EXPECT_TRUE(c.run(2.0, 20.0, 0.0, goal).feasible());               // straight up
  c.risk.slope_turn_sampling = SlopeTurnSampling::kProject;          // moved onto the bound instead
  EXPECT_TRUE(c.run(0.0, 20.0, yaw0, goal, 1.75, 2.25).feasible());
  c.risk.slope_turn_sampling = SlopeTurnSampling::kReject;
  test::paint_slope(
      c.map, [](double, double) { return true; }, 14.5 * kDeg, 0.0);
  EXPECT_TRUE(c.run(0.0, 20.0, yaw0, goal, 1.75, 2.25).feasible());  // below xi_min
  c.params.risk_constraints = false;
  test::paint_slope(
      c.map, [](double, double) { return true; }, 30.0 * kDeg, 0.0);
  EXPECT_TRUE(c.run(0.0, 20.0, yaw0, goal, 1.75, 2.25).feasible());
}

// Out of the heading band (the ground yawed the robot to 40 deg off the ascent,
// lambda2 30): a rollout turning back into the band is feasible, also with the
// sides further apart than slope_max_side_diff_mps; one that holds or widens
// the deviation is not. Without this every rollout broke the constraint at
// state 1 and the robot stood on the slope (tests/sim SimSilRestart.ClimbsUpTheSlopeFromRest).
TEST(RiskConstraints, OutOfTheHeadingBandTurningBackIsAllowed) {
  Corridor c = on_the_slope();
  const GoalPoint goal{30.0, 20.0};
  c.risk.slope_max_side_diff_mps = 0.4;
  const double yaw0 = 40.0 * kDeg;
  // 0.25 s with the sides up to 1 m/s apart (omega -1 / (1.5 * 1.1) = -0.61 rad/s: to 33 deg),
  // then 0.3 m/s apart (0.4 allowed in the band) for the rest of the 2 s horizon.
  const auto turn_back = [&](double left_mps, double right_mps) {
    Planner planner(c.params, c.vehicle, c.risk);
    std::vector<float> left(planner.steps(), 2.15f), right(planner.steps(), 1.85f);
    for (int t = 0; t < 5; ++t) {
      left[static_cast<std::size_t>(t)] = static_cast<float>(left_mps);
      right[static_cast<std::size_t>(t)] = static_cast<float>(right_mps);
    }
    return planner.evaluate(c.map, VehicleState{0.0, 20.0, yaw0, 2.0, 2.0}, goal, left.data(),
                            right.data());
  };
  EXPECT_TRUE(turn_back(2.5, 1.5).feasible());  // 1 m/s apart while out of the band
  EXPECT_EQ(turn_back(1.5, 2.5).violations, kViolationHeading);           // turning away first
  EXPECT_EQ(c.run(2.0, 20.0, yaw0, goal).violations, kViolationHeading);  // straight on
  c.risk.slope_max_side_diff_mps = 0.0;
  EXPECT_TRUE(turn_back(2.5, 1.5).feasible());
}

// The turn back may end inside the band: from 34 deg (lambda2 30), the sides
// 1 m/s apart for 0.5 s bring the heading to about 16 deg, inside the band,
// still closing on the ascent; then the wheels come together (3 steps) and the
// robot drives straight. Before stop 23 the state that re-entered the band
// with the sides 1 m/s apart (0.4 allowed) broke the rule, and a robot standing
// outside the band found no feasible rollout. Turning on past the ascent (dev
// growing again) with the sides apart still breaks it.
TEST(RiskConstraints, TheTurnBackMayEndInsideTheBand) {
  Corridor c = on_the_slope();
  const GoalPoint goal{30.0, 20.0};
  c.risk.slope_max_side_diff_mps = 0.4;
  const double yaw0 = 34.0 * kDeg;
  const auto turn_back = [&](int turn_steps) {
    Planner planner(c.params, c.vehicle, c.risk);
    std::vector<float> left(planner.steps(), 2.0f), right(planner.steps(), 2.0f);
    for (int t = 0; t < turn_steps; ++t) {
      left[static_cast<std::size_t>(t)] = 2.5f;
      right[static_cast<std::size_t>(t)] = 1.5f;
    }
    return planner.evaluate(c.map, VehicleState{0.0, 20.0, yaw0, 2.0, 2.0}, goal, left.data(),
                            right.data());
  };
  EXPECT_TRUE(turn_back(10).feasible());
  EXPECT_EQ(turn_back(40).violations, kViolationHeading);  // on through the ascent and out
}

TEST(RiskConstraints, TipOver) {
  Corridor c;
  c.map = test::flat_map(400, 400, 0.1, CellState::kFree);
  c.vehicle.cog_height_m = 1.0;  // limit W g / (2 h) = 1.1 * 9.80665 / 2 = 5.3937 m/s^2
  const double limit = 1.1 * 9.80665 / 2.0;
  const double b_eff = 1.5 * 1.1;
  // Right wheel 5 m/s, left x: v omega = (25 - x^2) / (2 B_eff).
  const auto left_for = [&](double a) { return std::sqrt(25.0 - 2.0 * b_eff * a); };
  const RolloutCost inside =
      c.run(0.0, 20.0, 0.0, GoalPoint{30.0, 20.0}, left_for(0.99 * limit), 5.0);
  EXPECT_TRUE(inside.feasible());
  const RolloutCost outside =
      c.run(0.0, 20.0, 0.0, GoalPoint{30.0, 20.0}, left_for(1.01 * limit), 5.0);
  EXPECT_EQ(outside.violations, kViolationTip);
  c.risk.tip_safety_factor = 1.05;
  EXPECT_TRUE(c.run(0.0, 20.0, 0.0, GoalPoint{30.0, 20.0}, left_for(1.01 * limit), 5.0).feasible());
}

// The ground's grip (vehicle.max_lateral_accel_mps2) bounds |v omega| for every
// pipeline, risk constraints or not; RAMP's tip limit still applies where it is
// the lower one. Same turn as above: v omega = (25 - left^2) / (2 B_eff).
TEST(RiskConstraints, GripBoundsLateralAccelerationForEveryPipeline) {
  Corridor c;
  c.map = test::flat_map(400, 400, 0.1, CellState::kFree);
  const double b_eff = 1.5 * 1.1;
  const auto left_for = [&](double a) { return std::sqrt(25.0 - 2.0 * b_eff * a); };
  const GoalPoint goal{30.0, 20.0};
  c.params.risk_constraints = false;
  EXPECT_TRUE(c.run(0.0, 20.0, 0.0, goal, left_for(2.0), 5.0).feasible());  // 0: no limit
  c.vehicle.max_lateral_accel_mps2 = 1.5;
  EXPECT_TRUE(c.run(0.0, 20.0, 0.0, goal, left_for(0.99 * 1.5), 5.0).feasible());
  EXPECT_EQ(c.run(0.0, 20.0, 0.0, goal, left_for(1.01 * 1.5), 5.0).violations, kViolationTip);
  c.params.risk_constraints = true;  // tip limit 10.8 m/s^2: the grip is the lower one
  EXPECT_EQ(c.run(0.0, 20.0, 0.0, goal, left_for(1.01 * 1.5), 5.0).violations, kViolationTip);
  c.vehicle.max_lateral_accel_mps2 = 20.0;  // now the tip limit binds
  c.vehicle.cog_height_m = 1.0;             // 5.39 m/s^2, within the wheels' reach
  const double tip = 1.1 * 9.80665 / (2.0 * c.vehicle.cog_height_m);
  EXPECT_TRUE(c.run(0.0, 20.0, 0.0, goal, left_for(0.99 * tip), 5.0).feasible());
  EXPECT_EQ(c.run(0.0, 20.0, 0.0, goal, left_for(1.01 * tip), 5.0).violations, kViolationTip);
}

}  // namespace
}  // namespace ramp::core
