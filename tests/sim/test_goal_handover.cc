// The goal is handed over in SIL under the robot's own goal checks, as its
// DDS goal input judges it in HIL (app::goal_rules): a goal the robot refuses
// is the trial's own outcome (goal_refused), never "stuck"; goals beyond the
// map up to dds.goal_max_distance_m are taken.
#include <gtest/gtest.h>

#include <cmath>

#include "app/sim/pipeline.hpp"
#include "app/sim/sil.hpp"
#include "sim_fixture.hpp"

namespace ramp::sim {
namespace {

app::Settings robot_for(const Scenario& s) {
  const app::Settings robot =
      app::load_settings_file(std::string(RAMP_SOURCE_DIR) + "/" + s.robot_config);
  return pipeline_settings(robot, "ramp60", default_alpha_scale(robot));
}

TEST(GoalHandover, AGoalFartherThanTheConfiguredDistanceIsRefusedAndEndsTheTrial) {
  Scenario s = test::shipped("hill30");
  app::Settings robot = robot_for(s);
  robot.dds.goal_max_distance_m = 20.0;  // the goal is 50 m away
  const TrialResult r = run_trial(s, robot, 1, "ramp60", RAMP_SOURCE_DIR);
  EXPECT_EQ(r.report.outcome, Outcome::kGoalRefused);
  EXPECT_EQ(r.goal_verdict, app::GoalVerdict::kTooFar);
  EXPECT_DOUBLE_EQ(r.report.t_s, 0.0);
  ASSERT_FALSE(r.trace.empty());
  EXPECT_EQ(r.trace.back().state, app::DriveState::kNoGoal);
}

// The shipped configs take goals well beyond their 100 m map: hill30's goal
// moved 150 m out is handed over (the trial is cut at 1 s: only the hand-over
// is judged here).
TEST(GoalHandover, GoalsBeyondTheMapAreTakenByTheShippedConfigs) {
  for (const char* name : {"hill30", "warthog-cones25", "husky-hill30"}) {
    Scenario s = test::shipped(name);
    s.outcome.time_limit_s = 1.0;
    const app::Settings robot = robot_for(s);
    ASSERT_GT(robot.dds.goal_max_distance_m, 1.5 * robot.map.size_m) << name;
    s.goal.x_m = s.start.x_m + 1.5 * robot.map.size_m;
    s.terrain.beyond_m = 500.0;  // the goal stays on the terrain
    const TrialResult r = run_trial(s, robot, 1, "ramp60", RAMP_SOURCE_DIR);
    EXPECT_EQ(r.goal_verdict, app::GoalVerdict::kAccepted) << name;
    EXPECT_NE(r.report.outcome, Outcome::kGoalRefused) << name;
  }
}

// And the planner heads for it: 150 m out, beyond the 100 m map, the Warthog
// drives off towards it along the run-up (time-to-go on the remaining distance).
TEST(GoalHandover, TheRobotHeadsForAGoalBeyondTheMap) {
  Scenario s = test::shipped("hill30");
  s.outcome.time_limit_s = 3.0;
  const app::Settings robot = robot_for(s);
  s.goal.x_m = s.start.x_m + 1.5 * robot.map.size_m;
  s.terrain.beyond_m = 500.0;
  const TrialResult r = run_trial(s, robot, 1, "ramp60", RAMP_SOURCE_DIR);
  ASSERT_FALSE(r.trace.empty());
  EXPECT_GT(r.trace.back().x_m, s.start.x_m + 3.0);
  EXPECT_LT(std::abs(r.trace.back().y_m - s.start.y_m), 1.0);
}

}  // namespace
}  // namespace ramp::sim
