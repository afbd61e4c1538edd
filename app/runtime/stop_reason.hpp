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
  // Wheel driver faults (drive_faults.hpp has which latch and how each clears).
  kCanBusOff,              // the CAN controller reported bus-off
  kCanBusOffRepeated,      // bus-off watchdog.bus_off_latch_count times within the window: latched
  kCanSendRefused,         // the transport refused a frame
  kDriveFeedbackStale,     // a running drive's statusword or velocity stopped arriving
  kWheelSpeedBeyondLimit,  // a measured wheel speed above the platform's limit
  kWheelSpeedFarFromCommand,  // a measured wheel speed far from the command, for long
  kForeignMaster,             // a heartbeat on ramp's own NMT master COB-ID: latched
  kDriveNmtNotOperational,    // a running drive's heartbeat says it is not NMT operational
};

// A stop because the wheel side failed (link, drive, or a fault of drive_faults.hpp).
constexpr bool is_wheel_fault(DriveState s) noexcept {
  return s == DriveState::kCanDown || s == DriveState::kDriveFault || s >= DriveState::kCanBusOff;
}

// A stop because something is wrong: not idle, arrived, expired, waiting for
// the first map or the drives, shutting down, or blocked by the terrain.
constexpr bool is_fault_stop(DriveState s) noexcept {
  return s != DriveState::kDriving && s != DriveState::kNoGoal && s != DriveState::kGoalReached &&
         s != DriveState::kGoalExpired && s != DriveState::kNoMap &&
         s != DriveState::kCanStarting && s != DriveState::kShutdown &&
         s != DriveState::kPlanInfeasible;
}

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
    case DriveState::kCanBusOff:
      return "stopping: CAN bus-off";
    case DriveState::kCanBusOffRepeated:
      return "stopping: CAN bus-off repeated (latched: re-arm by ramp/arm or SIGUSR1)";
    case DriveState::kCanSendRefused:
      return "stopping: CAN send refused";
    case DriveState::kDriveFeedbackStale:
      return "stopping: drive feedback stale";
    case DriveState::kWheelSpeedBeyondLimit:
      return "stopping: wheel speed beyond the platform limit";
    case DriveState::kWheelSpeedFarFromCommand:
      return "stopping: wheel speed far from the command";
    case DriveState::kForeignMaster:
      return "stopping: another NMT master on ramp's heartbeat COB-ID (latched: re-arm by "
             "ramp/arm or SIGUSR1)";
    case DriveState::kDriveNmtNotOperational:
      return "stopping: drive not NMT operational";
  }
  return "?";
}

}  // namespace ramp::app
