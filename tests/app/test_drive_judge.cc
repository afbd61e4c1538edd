// judge(): input situations and the drive state each must give, in the
// control cycle's priority order (drive_judge.hpp). One row a situation; a
// row breaks one thing at a time, or two to show which one wins.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "app/runtime/drive_judge.hpp"

namespace ramp::app {
namespace {

constexpr std::int64_t kNow_ns = 100'000'000'000;  // 100 s on the monotonic clock
constexpr std::int64_t kMs_ns = 1'000'000;

// Every input fresh, far from the goal: driving.
CycleInputs fresh() {
  CycleInputs in;
  in.have_goal = true;
  in.have_pose = true;
  in.pose_received_ns = kNow_ns - 10 * kMs_ns;
  in.last_scan_ns = kNow_ns - 10 * kMs_ns;
  in.have_map = true;
  in.map_taken_ns = kNow_ns - 10 * kMs_ns;
  in.goal_distance_m = 15.0;
  return in;
}

struct Row {
  const char* situation;
  std::function<void(CycleInputs&)> change;
  DriveState want;
};

TEST(DriveJudge, InputSituationsGiveTheirDriveStateInPriorityOrder) {
  JudgeLimits limits;  // pose 0.2 s, LiDAR 0.5 s, map 0.5 s, goal radius 1 m
  const Row rows[] = {
      {"every input fresh", [](CycleInputs&) {}, DriveState::kDriving},
      {"shutdown beats everything",
       [](CycleInputs& in) {
         in.shutdown = true;
         in.have_goal = false;
         in.wheels = DriveState::kForeignMaster;
       },
       DriveState::kShutdown},
      {"no goal", [](CycleInputs& in) { in.have_goal = false; }, DriveState::kNoGoal},
      {"goal expired",
       [](CycleInputs& in) {
         in.have_goal = false;
         in.goal_expired = true;
       },
       DriveState::kGoalExpired},
      {"no goal beats a stale pose",
       [](CycleInputs& in) {
         in.have_goal = false;
         in.have_pose = false;
       },
       DriveState::kNoGoal},
      {"no pose yet", [](CycleInputs& in) { in.have_pose = false; }, DriveState::kNoPose},
      {"pose older than pose_timeout_s",
       [](CycleInputs& in) { in.pose_received_ns = kNow_ns - 201 * kMs_ns; }, DriveState::kNoPose},
      {"pose just within pose_timeout_s",
       [](CycleInputs& in) { in.pose_received_ns = kNow_ns - 200 * kMs_ns; }, DriveState::kDriving},
      {"a static pose never ages",
       [](CycleInputs& in) {
         in.static_pose = true;
         in.pose_received_ns = 0;
       },
       DriveState::kDriving},
      {"stale pose beats an odometry jump",
       [](CycleInputs& in) {
         in.pose_received_ns = kNow_ns - kMs_ns * 1000;
         in.odom_hold = true;
       },
       DriveState::kNoPose},
      {"odometry jump hold", [](CycleInputs& in) { in.odom_hold = true; }, DriveState::kOdomJump},
      {"odometry jump beats stale LiDAR",
       [](CycleInputs& in) {
         in.odom_hold = true;
         in.last_scan_ns = 0;
       },
       DriveState::kOdomJump},
      {"no scan ever", [](CycleInputs& in) { in.last_scan_ns = 0; }, DriveState::kNoLidar},
      {"scan older than lidar_timeout_s",
       [](CycleInputs& in) { in.last_scan_ns = kNow_ns - 501 * kMs_ns; }, DriveState::kNoLidar},
      {"recent clock mismatch",
       [](CycleInputs& in) { in.clock_mismatch_ns = kNow_ns - 100 * kMs_ns; },
       DriveState::kClockMismatch},
      {"old clock mismatch is forgotten",
       [](CycleInputs& in) { in.clock_mismatch_ns = kNow_ns - 600 * kMs_ns; },
       DriveState::kDriving},
      {"stale LiDAR beats a clock mismatch",
       [](CycleInputs& in) {
         in.last_scan_ns = 0;
         in.clock_mismatch_ns = kNow_ns;
       },
       DriveState::kNoLidar},
      {"no map yet", [](CycleInputs& in) { in.have_map = false; }, DriveState::kNoMap},
      {"clock mismatch beats no map",
       [](CycleInputs& in) {
         in.have_map = false;
         in.clock_mismatch_ns = kNow_ns;
       },
       DriveState::kClockMismatch},
      {"no new map within map_timeout_s",
       [](CycleInputs& in) { in.map_taken_ns = kNow_ns - 501 * kMs_ns; }, DriveState::kMapStale},
      {"a drive fault", [](CycleInputs& in) { in.wheels = DriveState::kDriveFault; },
       DriveState::kDriveFault},
      {"a latched foreign master", [](CycleInputs& in) { in.wheels = DriveState::kForeignMaster; },
       DriveState::kForeignMaster},
      {"a stale map beats a wheel fault",
       [](CycleInputs& in) {
         in.map_taken_ns = kNow_ns - 600 * kMs_ns;
         in.wheels = DriveState::kCanBusOff;
       },
       DriveState::kMapStale},
      {"a latched fault beats no goal",
       [](CycleInputs& in) {
         in.have_goal = false;
         in.wheels = DriveState::kForeignMaster;
         in.wheels_latched = true;
       },
       DriveState::kForeignMaster},
      {"a latched fault beats a stale pose",
       [](CycleInputs& in) {
         in.pose_received_ns = 0;
         in.wheels = DriveState::kCanBusOffRepeated;
         in.wheels_latched = true;
       },
       DriveState::kCanBusOffRepeated},
      {"shutdown beats a latched fault",
       [](CycleInputs& in) {
         in.shutdown = true;
         in.wheels = DriveState::kForeignMaster;
         in.wheels_latched = true;
       },
       DriveState::kShutdown},
      {"drives not up yet", [](CycleInputs& in) { in.wheels = DriveState::kCanStarting; },
       DriveState::kCanStarting},
      {"within the goal radius", [](CycleInputs& in) { in.goal_distance_m = 1.0; },
       DriveState::kGoalReached},
      {"a wheel fault beats goal reached",
       [](CycleInputs& in) {
         in.goal_distance_m = 0.0;
         in.wheels = DriveState::kCanSendRefused;
       },
       DriveState::kCanSendRefused},
  };
  for (const Row& r : rows) {
    CycleInputs in = fresh();
    r.change(in);
    EXPECT_EQ(judge(in, limits, kNow_ns), r.want)
        << r.situation << ": got '" << drive_state_name(judge(in, limits, kNow_ns)) << "', want '"
        << drive_state_name(r.want) << "'";
  }
}

TEST(DriveJudge, TheSameInputsGiveTheSameState) {
  const CycleInputs in = fresh();
  const JudgeLimits limits;
  for (int i = 0; i < 3; ++i) EXPECT_EQ(judge(in, limits, kNow_ns), DriveState::kDriving);
}

}  // namespace
}  // namespace ramp::app
