// The MuJoCo vehicle on scenario terrain and the outcome detector: it climbs
// the 30 deg hill, holds on it, slides when spun on it, hits a rock at speed,
// gets stuck, tips. Deterministic: fixed step, no randomness but the seed.
#include <gtest/gtest.h>

#include <cmath>

#include "app/sim/outcome.hpp"
#include "app/sim/vehicle.hpp"
#include "sim_fixture.hpp"

namespace ramp::sim {
namespace {

struct Drive {
  Outcome outcome = Outcome::kRunning;
  OutcomeReport report;
  VehicleState last;
};

// Drives fixed side speeds for duration_s or until an outcome.
Drive drive(const Scenario& s, const World& w, double left_mps, double right_mps,
            double duration_s) {
  auto v = make_mujoco_vehicle(w, s, 5.0);
  OutcomeDetector det(s, w);
  v->set_wheel_targets(left_mps, right_mps);
  Drive d;
  const int steps = static_cast<int>(std::lround(duration_s / v->step_s()));
  for (int i = 0; i < steps && d.outcome == Outcome::kRunning; ++i) {
    v->step();
    d.last = v->state();
    d.outcome = det.update(d.last, v->contacts(), 0.5 * (left_mps + right_mps));
  }
  d.report = det.report();
  return d;
}

TEST(SimVehicle, RestsOnTheGroundAtTheStart) {
  const Scenario s = test::flat_ground();
  const World w = build_world(s, 1);
  const Drive d = drive(s, w, 0.0, 0.0, 2.0);
  EXPECT_EQ(d.outcome, Outcome::kRunning);
  EXPECT_NEAR(d.last.position_m.z(), 0.0, 0.05);  // base_link at ground level
  EXPECT_LT(d.last.velocity_mps.norm(), 0.05);
}

TEST(SimVehicle, ClimbsTheThirtyDegreeHillStraight) {
  Scenario s = test::shipped("hill30");
  s.rocks.count = 0;
  const World w = build_world(s, 1);
  const Drive d = drive(s, w, 3.0, 3.0, 14.0);
  EXPECT_EQ(d.outcome, Outcome::kRunning) << kOutcomeNames[static_cast<int>(d.outcome)].first;
  EXPECT_GT(d.last.position_m.x(), crest_x_m(s.terrain) + 3.0);  // over the crest
  EXPECT_NEAR(d.last.position_m.z(), s.terrain.hill_height_m, 0.1);
  EXPECT_NEAR(d.last.position_m.y(), 0.0, 0.3);
  EXPECT_GT(d.report.max_pitch_deg, 25.0);  // it really was on the slope
}

TEST(SimVehicle, HoldsOnTheSlopeWithZeroCommand) {
  Scenario s = test::shipped("hill30");
  s.rocks.count = 0;
  s.start.x_m = s.terrain.runup_m + 4.0;  // mid-slope
  const World w = build_world(s, 1);
  auto v = make_mujoco_vehicle(w, s, 5.0);
  for (int i = 0; i < 1000; ++i) v->step();  // settle
  const double x0 = v->state().position_m.x();
  for (int i = 0; i < 3000; ++i) v->step();
  EXPECT_NEAR(v->state().position_m.x(), x0, 0.1);
}

TEST(SimVehicle, SpinTurnOnTheSlopeSlidesOrTips) {
  Scenario s = test::shipped("hill30");
  s.rocks.count = 0;
  s.start.x_m = s.terrain.runup_m + 4.0;
  const World w = build_world(s, 1);
  const Drive d = drive(s, w, -2.5, 2.5, 6.0);
  EXPECT_TRUE(d.outcome == Outcome::kSlide || d.outcome == Outcome::kTipOver)
      << kOutcomeNames[static_cast<int>(d.outcome)].first;
}

TEST(SimVehicle, HitsARockAtSpeed) {
  const Scenario s = test::flat_ground();
  World w = build_world(s, 1);
  Obstacle rock;
  rock.half_m = {0.7, 0.7, 0.7};
  rock.center_m = {10.0, 0.0, 0.35};
  w.obstacles.push_back(rock);
  const Drive d = drive(s, w, 4.0, 4.0, 10.0);
  ASSERT_EQ(d.outcome, Outcome::kCollision);
  EXPECT_FALSE(d.report.hit_structure);
  EXPECT_GT(d.report.impact_speed_mps, 3.0);
  EXPECT_LT(d.report.min_rock_clearance_m, 1.0);
}

TEST(SimVehicle, StandingStillIsStuck) {
  const Scenario s = test::flat_ground();
  const World w = build_world(s, 1);
  const Drive d = drive(s, w, 0.0, 0.0, 15.0);
  EXPECT_EQ(d.outcome, Outcome::kStuck);
  EXPECT_NEAR(d.report.t_s, s.outcome.stuck_window_s, 1.01);
}

TEST(SimVehicle, ReachesAGoalOnFlatGroundAndTimesOut) {
  Scenario s = test::flat_ground();
  s.goal = {8.0, 0.0, 1.0};
  World w = build_world(s, 1);
  EXPECT_EQ(drive(s, w, 2.0, 2.0, 10.0).outcome, Outcome::kGoal);
  s.goal = {40.0, 0.0, 1.0};
  s.outcome.time_limit_s = 3.0;
  EXPECT_EQ(drive(s, w, 1.0, 1.0, 10.0).outcome, Outcome::kTimeout);
}

TEST(SimVehicle, RollPastTheLimitIsATipOver) {
  Scenario s = test::flat_ground();
  const World w = build_world(s, 1);
  OutcomeDetector det(s, w);
  VehicleState st;
  st.t_s = 1.0;
  st.rotation = Eigen::AngleAxisd(0.9, Eigen::Vector3d::UnitX());  // 52 deg
  EXPECT_EQ(det.update(st, {}, 0.0), Outcome::kTipOver);
}

TEST(SimVehicle, SameInputsSameTrajectory) {
  Scenario s = test::shipped("hill30");
  s.rocks.count = 0;
  const World w = build_world(s, 1);
  const Drive a = drive(s, w, 3.0, 2.5, 6.0), b = drive(s, w, 3.0, 2.5, 6.0);
  EXPECT_EQ(a.last.position_m, b.last.position_m);
}

}  // namespace
}  // namespace ramp::sim
