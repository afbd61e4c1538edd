// The 20 Hz control cycle: take the newest map, pose and goal, run one MPPI
// planning cycle, and command the wheels; or bring the robot to a controlled
// stop and say why. Runs on the planner's cyclic thread: noexcept, no
// allocation, no locks (the planner's TBB arena does the parallel work).
#pragma once

#include <atomic>
#include <cstdint>

#include "app/config/settings.hpp"
#include "app/runtime/controlled_stop.hpp"
#include "app/runtime/stop_reason.hpp"
#include "ramp/core/plan/planner.hpp"
#include "ramp/core/terrain_map.hpp"
#include "ramp/core/types.hpp"
#include "ramp/hal/can/wheel_command.hpp"
#include "ramp/rt/cyclic_thread.hpp"
#include "ramp/rt/latency_histogram.hpp"
#include "ramp/rt/mailbox.hpp"

namespace ramp::app {

struct Goal {
  double x_m = 0.0;
  double y_m = 0.0;
};

// Written by the input threads, read by the control cycle (one reader each).
struct ControlInputs {
  rt::Mailbox<core::StampedPose> pose;      // odometry: base_link in odom
  rt::Mailbox<core::StampedPose> map_pose;  // the same samples, for the mapper
  rt::Mailbox<Goal> goal;
  rt::Mailbox<core::TerrainMap> map;        // written by the mapper
  std::atomic<std::int64_t> last_scan_ns{0};  // CLOCK_MONOTONIC of the newest slice
  bool static_pose = false;  // a parked robot / bench: the pose never goes stale
};

// Published by the control cycle for the status line and telemetry.
struct ControlStatus {
  std::atomic<DriveState> state{DriveState::kNoGoal};
  std::atomic<std::uint64_t> cycles{0};
  std::atomic<std::uint64_t> plans{0};
  std::atomic<std::uint64_t> plans_infeasible{0};
  std::atomic<std::uint64_t> stops_commanded{0};
  std::atomic<std::uint64_t> rejected_inputs{0};
  std::atomic<std::uint64_t> unsent_commands{0};  // no wheel sink configured
  std::atomic<double> left_mps{0.0};
  std::atomic<double> right_mps{0.0};
  std::atomic<int> feasible_samples{0};
  rt::LatencyHistogram plan_ns;
};

class ControlTask final : public rt::CyclicTask {
 public:
  // `wheels` may be null (a replay without CAN): commands are then counted as
  // unsent. Planner and wheels outlive the task.
  ControlTask(const Settings& settings, ControlInputs& inputs, core::Planner& planner,
              hal::WheelCommandSink* wheels);
  void on_cycle(const rt::CycleInfo& info) noexcept override;
  [[nodiscard]] const ControlStatus& status() const noexcept { return status_; }

 private:
  [[nodiscard]] DriveState check_inputs(std::int64_t now_ns) noexcept;
  [[nodiscard]] WheelSpeeds plan(DriveState& state) noexcept;

  const WatchdogParams watchdog_;
  const double period_s_;
  const double goal_radius_m_;
  ControlInputs& inputs_;
  core::Planner& planner_;
  hal::WheelCommandSink* wheels_;
  ControlStatus status_;
  WheelSpeeds last_cmd_;
  bool have_pose_ = false;
  bool have_goal_ = false;
  bool have_map_ = false;
  std::int64_t pose_rx_ns_ = 0;  // when the current pose was taken
};

}  // namespace ramp::app
