// The 20 Hz control cycle: take the newest map, pose and goal, plan, and
// command the wheels, or bring the robot to a controlled stop and say why.
// Runs on the planner's cyclic thread: noexcept, no allocation, no locks.
#pragma once

#include <atomic>
#include <cstdint>

#include "app/config/settings.hpp"
#include "app/runtime/controlled_stop.hpp"
#include "app/runtime/stop_reason.hpp"
#include "ramp/core/types.hpp"
#include "ramp/rt/cyclic_thread.hpp"
#include "ramp/rt/mailbox.hpp"

namespace ramp::app {

struct Goal {
  double stamp_s = 0.0;
  double x_m = 0.0;
  double y_m = 0.0;
};

// Written by the input threads, read by the control cycle.
struct ControlInputs {
  rt::Mailbox<core::StampedPose> pose;      // odometry (odom <- base_link)
  rt::Mailbox<Goal> goal;
  std::atomic<std::int64_t> last_scan_ns{0};  // CLOCK_MONOTONIC of the newest scan
};

// Anything that takes wheel speeds each cycle (the CAN sink, a test fake).
class WheelSink {
 public:
  virtual ~WheelSink() = default;
  // Real-time safe. False when the command could not be delivered.
  [[nodiscard]] virtual bool send(const WheelSpeeds& cmd) noexcept = 0;
};

// Published by the control cycle for the status line and telemetry.
struct ControlStatus {
  std::atomic<DriveState> state{DriveState::kNoGoal};
  std::atomic<std::uint64_t> cycles{0};
  std::atomic<std::uint64_t> stops_commanded{0};
  std::atomic<std::uint64_t> sink_failures{0};
  std::atomic<std::uint64_t> rejected_inputs{0};
  std::atomic<double> left_mps{0.0};
  std::atomic<double> right_mps{0.0};
};

class ControlTask final : public rt::CyclicTask {
 public:
  ControlTask(const Settings& settings, ControlInputs& inputs, WheelSink* sink);
  void on_cycle(const rt::CycleInfo& info) noexcept override;
  [[nodiscard]] const ControlStatus& status() const noexcept { return status_; }

 private:
  [[nodiscard]] DriveState check_inputs(std::int64_t now_ns) noexcept;

  const WatchdogParams watchdog_;
  const double period_s_;
  const double goal_radius_m_;
  ControlInputs& inputs_;
  WheelSink* sink_;
  ControlStatus status_;
  WheelSpeeds last_cmd_;
  bool have_pose_ = false;
  bool have_goal_ = false;
  std::int64_t pose_rx_ns_ = 0;  // when the current pose was taken
};

}  // namespace ramp::app
