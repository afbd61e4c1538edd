// Why the robot is (or is not) driving: the status every watcher sees.
#pragma once

#include <cstdint>

namespace ramp::app {

enum class DriveState : std::uint8_t {
  kDriving = 0,
  kNoGoal,  // idle: nothing to do
  kGoalReached,
  kNoPose,          // odometry never arrived or is stale
  kNoLidar,         // no scan within watchdog.lidar_timeout_s
  kNoMap,           // the mapper has not produced a map yet
  kCanDown,         // the wheel command sink reports an error
  kPlanInfeasible,  // every rollout violated a constraint
  kBadInput,        // NaN pose or goal
  kShutdown,
  kClockMismatch,  // LiDAR slices fall outside the odometry history (clocks disagree)
  kDriveFault,     // a drive reports a fault (or lost its heartbeat): status names it
  kCanStarting,    // the drives are not up yet (no peer, bring-up): waiting
  kGoalExpired,    // the goal was older than watchdog.goal_timeout_s
  kOdomJump,       // the pose moved farther than the wheels could (odom_jump.hpp)
  kMapStale,       // no new map within watchdog.map_timeout_s: the mapper stalled
};

constexpr const char* drive_state_name(DriveState s) noexcept {
  switch (s) {
    case DriveState::kDriving:
      return "driving";
    case DriveState::kNoGoal:
      return "stopped: no goal";
    case DriveState::kGoalReached:
      return "stopped: goal reached";
    case DriveState::kNoPose:
      return "stopping: odometry stale";
    case DriveState::kNoLidar:
      return "stopping: lidar stale";
    case DriveState::kNoMap:
      return "stopping: no map yet";
    case DriveState::kCanDown:
      return "stopping: CAN link down, retrying";
    case DriveState::kPlanInfeasible:
      return "stopping: every plan infeasible";
    case DriveState::kBadInput:
      return "stopping: non-finite input rejected";
    case DriveState::kShutdown:
      return "stopped: shutdown";
    case DriveState::kClockMismatch:
      return "stopping: lidar and odometry clocks disagree";
    case DriveState::kDriveFault:
      return "stopping: drive fault";
    case DriveState::kCanStarting:
      return "stopped: waiting for the drives";
    case DriveState::kGoalExpired:
      return "stopped: goal expired";
    case DriveState::kOdomJump:
      return "stopping: odometry jump";
    case DriveState::kMapStale:
      return "stopping: map stale (mapper stalled)";
  }
  return "?";
}

}  // namespace ramp::app
