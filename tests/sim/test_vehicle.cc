// The MuJoCo vehicle on scenario terrain and the outcome detector: it climbs
// the 30 deg hill, holds on it, slides when spun on it, hits a rock at speed,
// gets stuck, tips. Deterministic: fixed step, no randomness but the seed.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "app/config/settings.hpp"
#include "app/sim/outcome.hpp"
#include "app/sim/vehicle.hpp"
#include "sim_fixture.hpp"

namespace ramp::sim {
namespace {

// The body's heading in the world frame (REP-103: about z, from x).
double yaw(const VehicleState& st) {
  const Eigen::Matrix3d r = st.rotation.toRotationMatrix();
  return std::atan2(r(1, 0), r(0, 0));
}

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

// On a side slope the body spawns on the ground's plane, rolled left side up
// where the ground rises to the left (+y): spawned rolled the other way its
// wheels started inside the hill and the body was launched (tip-over at 0.3 s).
TEST(SimVehicle, RestsOnASideSlopeAtTheStart) {
  for (double yaw_deg : {0.0, 180.0}) {
    Scenario s = test::shipped("sideslope18");
    s.rocks.count = 0;
    s.start.yaw_deg = yaw_deg;
    const World w = build_world(s, 1);
    const Drive d = drive(s, w, 0.0, 0.0, 2.0);
    EXPECT_EQ(d.outcome, Outcome::kRunning) << yaw_deg;
    EXPECT_LT(d.last.velocity_mps.norm(), 0.1) << yaw_deg;
    // Left side up facing +x (ground rising along +y), right side up facing -x.
    const Eigen::Vector3d left = d.last.rotation * Eigen::Vector3d::UnitY();
    const double roll_deg = std::asin(left.z()) * 180.0 / std::numbers::pi;
    EXPECT_NEAR(roll_deg, yaw_deg == 0.0 ? 18.0 : -18.0, 2.0) << yaw_deg;
  }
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

// Just past hill30's rounded crest the ground under the wheels is no plane:
// with the body yawed off the ascent, one diagonal pair of wheels stands
// higher than the other. A rigid body rested on that pair alone, and a pivot
// (sides at -2.5 / +2.5 m/s) from rest, yawed 25 deg, turned it by 0-6 deg in
// 1 s at 0.5-1.5 m past the crest: the loaded pair gripped, the other spun.
// Robots that had stopped there for a rock backed down the slope instead and
// slid (docs/sim.md "The Warthog's rockers"). The Warthog's side rockers keep
// all four wheels on the ground: 68-71 deg.
TEST(SimVehicle, PivotsJustPastTheRoundedCrest) {
  Scenario s = test::shipped("hill30");
  s.rocks.count = 0;
  for (const double past_crest_m : {0.5, 1.0, 1.25, 1.5}) {
    s.start.x_m = crest_x_m(s.terrain) + past_crest_m;
    s.start.yaw_deg = 25.0;
    const World w = build_world(s, 1);
    auto v = make_mujoco_vehicle(w, s, 5.0);
    for (int i = 0; i < 1000; ++i) v->step();  // settle
    const double yaw0 = yaw(v->state());
    v->set_wheel_targets(-2.5, 2.5);
    double turned_rad = 0.0, before = yaw0;
    for (int i = 0; i < 1000; ++i) {  // 1 s; the yaw unwrapped step by step
      v->step();
      const double now = yaw(v->state());
      turned_rad += std::remainder(now - before, 2.0 * std::numbers::pi);
      before = now;
    }
    std::printf("%.2f m past the crest: %.0f deg in 1 s\n", past_crest_m,
                turned_rad * 180.0 / std::numbers::pi);
    EXPECT_GT(turned_rad, 0.6) << past_crest_m << " m past the crest";
  }
}

// Restarting up the 30 deg slope from walking pace (the foot of hill30, where
// the drills' robot stalled: docs/hil.md "Restart on the slope"): straight,
// the wheels have the grip (320 kg: 1570 N of 0.5 m g against 2718 N of
// friction, 3333 N of torque at 250 Nm per wheel); with the sides apart as a
// skid-steer turn has them, the body moves at about the slower side's speed
// (the faster side spins), and with that side near or below zero it stands or
// rolls back. Figures: printed.
TEST(SimVehicle, RestartsUpTheSlopeStraightButNotTurning) {
  Scenario s = test::shipped("hill30");
  s.rocks.count = 0;
  s.start.x_m = s.terrain.runup_m + 1.0;  // past the rounded foot, on 30 deg
  const World w = build_world(s, 1);
  const auto climb = [&](double left_mps, double right_mps) {
    auto v = make_mujoco_vehicle(w, s, 5.0);
    for (int i = 0; i < 500; ++i) v->step();  // settle, holding
    const double x0 = v->state().position_m.x();
    v->set_wheel_targets(left_mps, right_mps);
    double lowest_x = x0;
    for (int i = 0; i < 3000; ++i) {
      v->step();
      lowest_x = std::min(lowest_x, v->state().position_m.x());
    }
    const VehicleState st = v->state();
    std::printf(
        "sides %.1f / %.1f m/s from rest on 30 deg: x %.2f -> %.2f m in 3 s (lowest %.2f), "
        "speed %.2f m/s\n",
        left_mps, right_mps, x0, st.position_m.x(), lowest_x, st.velocity_mps.norm());
    return st.position_m.x() - x0;
  };
  // Measured: 1.5 / 1.5 +3.32 m; 1.0 / 1.0 +2.37 m; 2.2 / 0.5 +1.33 m at 0.51 m/s;
  // 2.2 / 0.1 +0.43 m at 0.13 m/s; -0.4 / 3.35 rolls back 0.69 m.
  EXPECT_GT(climb(1.5, 1.5), 3.0);
  EXPECT_GT(climb(1.0, 1.0), 2.0);
  EXPECT_LT(climb(2.2, 0.1), 0.6);    // the sides on the foot in the drills' stall
  EXPECT_LT(climb(-0.4, 3.35), 0.0);  // what RAMP asked for after stopping on the slope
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

// Yaw rate of a steady turn on flat ground over 0.5 s, after 1 s of straight
// driving and 0.5 s of the turn command, over (v_r - v_l) / track.
double turn_ratio(const Scenario& s, const World& w, double max_wheel_mps, double left,
                  double right) {
  auto v = make_mujoco_vehicle(w, s, max_wheel_mps);
  v->set_wheel_targets(0.5 * (left + right), 0.5 * (left + right));
  for (int i = 0; i < 1000; ++i) v->step();
  v->set_wheel_targets(left, right);
  for (int i = 0; i < 500; ++i) v->step();
  const double yaw0 = yaw(v->state());
  for (int i = 0; i < 500; ++i) v->step();
  const double rate = (yaw(v->state()) - yaw0) / (500 * v->step_s());
  return rate / ((right - left) / platform_spec(s.platform).track_m);
}

constexpr std::pair<double, double> kTurns[] = {{3.0, 2.0}, {3.0, 1.0}, {-1.0, 1.0}};

// The planner's skid-steer model (yaw rate = (v_r - v_l) / (track_slip_factor
// x track width)) must describe the simulated body it drives: with the
// paper-like 1.5 the body turned at a tenth of what the plans assumed, so every
// swerve round a rock went nearly straight into it (docs/sim.md "Why the
// robot hit the rocks it had mapped"). With hill30's drivetrain inertia
// (drive.reflected_inertia_kgm2 5) and the Warthog's rockers measured 0.458,
// 0.478 and 0.445 (a spin) for these three (0.358, 0.399 and 0.356 as a rigid
// body) against config/sim.yaml's model; the bare wheels gave 0.153, 0.146 and
// 0.116 (docs/sim.md "Turning and the wheels' inertia", "The Warthog's
// rockers").
//
// The same holds for the real robots' configs on the bodies of their hardware
// scenarios (warthog-cones25: the Warthog with its drivetrain inertia and
// rockers; husky-hill30: the Husky, rigid, with 1 kg m^2 reflected to each
// wheel, 0.456, 0.457 and 0.477 for the three turns below; bare wheels
// 0.09-0.11, 2 kg m^2 0.48-0.52, Coulomb 0.54). warthog-cones25's Warthog:
// 0.479, 0.507, 0.471.
class RobotConfigTurns : public ::testing::TestWithParam<const char*> {};

TEST_P(RobotConfigTurns, AsItsBodyTurns) {
  Scenario s = test::shipped(GetParam());
  s.terrain.hill_height_m = 0.0;
  s.rocks.count = 0;
  s.structures.count = 0;
  const app::Settings robot =
      app::load_settings_file(std::string(RAMP_SOURCE_DIR) + "/" + s.robot_config);
  const double model_ratio = 1.0 / robot.vehicle.track_slip_factor;
  ASSERT_DOUBLE_EQ(robot.vehicle.track_width_m, platform_spec(s.platform).track_m);
  const World w = build_world(s, 1);
  const double v = robot.vehicle.max_wheel_speed_mps;
  // The three turns of kTurns scaled to the platform's speed (5 m/s: as written).
  for (const auto& [left5, right5] : kTurns) {
    const double left = left5 * std::min(1.0, v / 3.0), right = right5 * std::min(1.0, v / 3.0);
    const double ratio = turn_ratio(s, w, v, left, right);
    std::printf("%s: sides %.2f / %.2f m/s: %.3f of (v_r - v_l) / track (model %.3f)\n", GetParam(),
                left, right, ratio, model_ratio);
    EXPECT_GT(ratio, 0.6 * model_ratio);
    EXPECT_LT(ratio, 1.5 * model_ratio);
  }
}

INSTANTIATE_TEST_SUITE_P(Shipped, RobotConfigTurns,
                         ::testing::Values("hill30", "warthog-cones25", "husky-hill30"));

// Why the body turns so little: MuJoCo's friction at a sliding contact is
// resolved in the bodies' inverse-inertia metric, and a 10 kg wheel is light
// along its rim, so the wheels slip round and grip little. Inertia reflected
// from the drivetrain (drive.reflected_inertia_kgm2) brings the turn towards
// rigid Coulomb skid-steer, 1 / (1 + (L / B)^2) of kinematic (0.55 for the
// Warthog's 1.0 m wheelbase and 1.1 m track), and never past it. Measured:
// docs/sim.md "Turning and the wheels' inertia".
TEST(SimVehicle, DrivetrainInertiaTurnsTheBodyTowardsCoulombSkidSteer) {
  Scenario s = test::flat_ground();
  const World w = build_world(s, 1);
  const PlatformSpec p = platform_spec(s.platform);
  const double coulomb = 1.0 / (1.0 + (p.wheelbase_m / p.track_m) * (p.wheelbase_m / p.track_m));
  for (const auto& [left, right] : kTurns) {
    s.drive.reflected_inertia_kgm2 = 0.0;
    const double bare = turn_ratio(s, w, 5.0, left, right);
    s.drive.reflected_inertia_kgm2 = 5.0;
    const double geared = turn_ratio(s, w, 5.0, left, right);
    std::printf("sides %.1f / %.1f m/s: %.3f bare, %.3f with 5 kg m^2 (Coulomb %.3f)\n", left,
                right, bare, geared, coulomb);
    EXPECT_GT(geared, 2.5 * bare);
    EXPECT_LT(geared, 1.05 * coulomb);
  }
}

// Stop distance from v0 with the wheel targets ramped to zero at a_mps2 (as
// the planner's commands brake), on flat ground or backing down the slope.
struct Braking {
  double v0_mps = 0.0, distance_m = 0.0;
};
Braking brake(const Scenario& s, const World& w, double v0_mps, double a_mps2) {
  auto v = make_mujoco_vehicle(w, s, 5.0);
  v->set_wheel_targets(v0_mps, v0_mps);
  for (int i = 0; i < 2000; ++i) v->step();
  const double x0 = v->state().position_m.x();
  Braking b;
  b.v0_mps = std::copysign(v->state().velocity_mps.norm(), v0_mps);
  double target = v0_mps;
  for (int i = 0; i < 4000; ++i) {
    target = std::copysign(std::max(0.0, std::abs(target) - a_mps2 * v->step_s()), v0_mps);
    v->set_wheel_targets(target, target);
    v->step();
  }
  b.distance_m = std::abs(v->state().position_m.x() - x0);
  return b;
}

// The planner brakes at vehicle.max_wheel_decel_mps2, and driving down a slope
// of xi_min or more at max_downhill_decel_mps2 (docs/planner.md "Braking"):
// the simulated body must follow both. On flat ground from 3 m/s it stopped
// in 0.912 m at 5 m/s^2 (v^2 / 2a 0.900), and in no less than 0.775 m with
// the targets dropped to zero at once (~5.8 m/s^2: 250 Nm a wheel against
// 320 kg and the drivetrain's inertia). Backing down 30 deg, gravity takes
// half of that torque and the velocity loop's integral lags: from 1 m/s at
// 1 m/s^2 it stopped in 0.438 m (v^2 / 2a 0.501), at 1.5 in 0.385 m (0.334),
// at 3 in 0.367 m (0.167) and at 5 in 0.359 m (0.100): about 1.1-1.8 m/s^2
// whatever it is asked for (from 0.5 and 2 m/s alike).
TEST(SimVehicle, BrakesAsTheSimRobotConfigModels) {
  const app::Settings robot = app::load_settings_file(std::string(RAMP_SOURCE_DIR) + "/" +
                                                      test::flat_ground().robot_config);
  const double decel = robot.vehicle.brake_decel_mps2(), accel = robot.vehicle.max_wheel_accel_mps2;
  ASSERT_GT(decel, accel);
  const Scenario flat = test::flat_ground();
  const World wf = build_world(flat, 1);
  const Braking level = brake(flat, wf, 3.0, decel);
  const Braking at_once = brake(flat, wf, 3.0, 1000.0);
  std::printf("flat, from %.2f m/s at %.1f m/s^2: %.3f m (v^2 / 2a %.3f); at once %.3f m\n",
              level.v0_mps, decel, level.distance_m, level.v0_mps * level.v0_mps / (2 * decel),
              at_once.distance_m);
  EXPECT_LT(level.distance_m, 1.05 * level.v0_mps * level.v0_mps / (2 * decel) + 0.02);
  EXPECT_GT(at_once.distance_m, level.v0_mps * level.v0_mps / (2 * 7.0));  // not much harder

  Scenario hill = test::shipped("hill30");
  hill.rocks.count = 0;
  hill.start.x_m = hill.terrain.runup_m + 5.0;  // mid-slope, backing down
  const World wh = build_world(hill, 1);
  const double downhill = robot.vehicle.downhill_decel_mps2();
  const Braking slope = brake(hill, wh, -1.0, downhill);
  const Braking slope_hard = brake(hill, wh, -1.0, decel);
  std::printf(
      "30 deg, backing from %.2f m/s at %.1f m/s^2: %.3f m (v^2 / 2a %.3f); at %.1f: "
      "%.3f m (%.3f)\n",
      slope.v0_mps, downhill, slope.distance_m, slope.v0_mps * slope.v0_mps / (2 * downhill), decel,
      slope_hard.distance_m, slope_hard.v0_mps * slope_hard.v0_mps / (2 * decel));
  EXPECT_LT(slope.distance_m, 1.05 * slope.v0_mps * slope.v0_mps / (2 * downhill) + 0.02);
  EXPECT_GT(slope_hard.distance_m, 2.0 * slope_hard.v0_mps * slope_hard.v0_mps / (2 * decel));
}

}  // namespace
}  // namespace ramp::sim
