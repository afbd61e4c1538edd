#include "app/runtime/drive_judge.hpp"

namespace ramp::app {
namespace {

bool stale(std::int64_t t_ns, double timeout_s, std::int64_t now_ns) noexcept {
  return t_ns == 0 || static_cast<double>(now_ns - t_ns) > timeout_s * 1e9;
}

}  // namespace

JudgeLimits JudgeLimits::from(const Settings& s) noexcept {
  return {.pose_timeout_s = s.watchdog.pose_timeout_s,
          .lidar_timeout_s = s.watchdog.lidar_timeout_s,
          .map_timeout_s = s.watchdog.map_timeout_s,
          .goal_radius_m = s.planner.goal_radius_m};
}

DriveState judge(const CycleInputs& in, const JudgeLimits& limits, std::int64_t now_ns) noexcept {
  if (in.shutdown) return DriveState::kShutdown;
  if (in.wheels_latched && in.wheels != DriveState::kDriving) return in.wheels;
  if (!in.have_goal) return in.goal_expired ? DriveState::kGoalExpired : DriveState::kNoGoal;
  if (!in.have_pose ||
      (!in.static_pose && stale(in.pose_received_ns, limits.pose_timeout_s, now_ns))) {
    return DriveState::kNoPose;
  }
  if (in.odom_hold) return DriveState::kOdomJump;
  if (stale(in.last_scan_ns, limits.lidar_timeout_s, now_ns)) return DriveState::kNoLidar;
  if (in.clock_mismatch_ns != 0 && !stale(in.clock_mismatch_ns, limits.lidar_timeout_s, now_ns)) {
    return DriveState::kClockMismatch;
  }
  if (!in.have_map) return DriveState::kNoMap;
  // The mapper publishes a map for every slice it maps: slices arriving
  // (the LiDAR is fresh) without new maps is a stalled mapper.
  if (static_cast<double>(now_ns - in.map_taken_ns) > limits.map_timeout_s * 1e9) {
    return DriveState::kMapStale;
  }
  if (in.wheels != DriveState::kDriving) return in.wheels;
  if (in.goal_distance_m <= limits.goal_radius_m) return DriveState::kGoalReached;
  return DriveState::kDriving;
}

}  // namespace ramp::app
