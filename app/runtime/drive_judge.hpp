// The control cycle's judgement: from what the cycle took (plain values, no
// channel, no clock) to the drive state, in a fixed priority order: shutdown;
// no goal / goal expired; odometry missing or stale; odometry jump; LiDAR
// stale; LiDAR and odometry clocks disagreeing; no map yet; map stale; the
// wheel side; goal reached; driving. Pure: the same inputs give the same
// state, tested from a table (tests/app/test_drive_judge.cc).
#pragma once

#include <cstdint>

#include "app/config/settings.hpp"
#include "app/runtime/stop_reason.hpp"

namespace ramp::app {

// What the cycle took, as of its wake-up time. Times are CLOCK_MONOTONIC
// nanoseconds; 0 means never.
struct CycleInputs {
  bool shutdown = false;      // SIGTERM: ramp down, then Shutdown
  bool have_goal = false;     // an active, finite goal not yet expired
  bool goal_expired = false;  // the last goal outlived watchdog.goal_timeout_s
  bool have_pose = false;
  bool static_pose = false;  // a parked robot: the pose never ages
  std::int64_t pose_received_ns = 0;
  bool odom_hold = false;  // standing for an odometry jump (OdomJumpRecovery)
  std::int64_t last_scan_ns = 0;
  std::int64_t clock_mismatch_ns = 0;  // the mapper's last LiDAR/odometry clock mismatch
  bool have_map = false;
  std::int64_t map_taken_ns = 0;
  DriveState wheels = DriveState::kDriving;  // the read stage's verdict (drive_faults.hpp)
  // A latched wheel fault waits for an operator's re-arm whatever the other
  // inputs say: it is shown before them (only shutdown ranks above it).
  bool wheels_latched = false;
  double goal_distance_m = 0.0;  // robot to goal, in the plane
};

struct JudgeLimits {
  double pose_timeout_s = 0.2;
  double lidar_timeout_s = 0.5;
  double map_timeout_s = 0.5;
  double goal_radius_m = 1.0;
  [[nodiscard]] static JudgeLimits from(const Settings& s) noexcept;
};

[[nodiscard]] DriveState judge(const CycleInputs& in, const JudgeLimits& limits,
                               std::int64_t now_ns) noexcept;

}  // namespace ramp::app
