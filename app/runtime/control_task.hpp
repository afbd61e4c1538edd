// The 20 Hz control cycle: take the newest map, pose and goal, run one MPPI
// planning cycle, and command the wheels; or bring the robot to a controlled
// stop and say why. Runs on the planner's cyclic thread: noexcept, no
// allocation, no locks (the planner's TBB arena does the parallel work).
#pragma once

#include <atomic>
#include <cstdint>

#include "app/config/settings.hpp"
#include "app/runtime/control_snapshot.hpp"
#include "app/runtime/controlled_stop.hpp"
#include "app/runtime/pose_history.hpp"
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
  bool active = true;  // false: a cancellation
};

// The data between the threads. Single writer each: the odometry input
// (poses), the goal input (goal), the mapper (map, map_telemetry and the
// scan fields), the control cycle (telemetry).
struct ControlInputs {
  explicit ControlInputs(std::size_t pose_history_size = 256) : poses(pose_history_size) {}

  PoseHistory poses;  // odometry: base_link in odom; read by the mapper and the control cycle
  rt::Mailbox<Goal> goal;
  rt::Mailbox<core::TerrainMap> map;            // mapper -> control cycle
  rt::Mailbox<core::TerrainMap> map_telemetry;  // mapper -> telemetry, at dds.map_rate_hz
  rt::Mailbox<ControlSnapshot> telemetry;       // control cycle -> telemetry
  std::atomic<std::int64_t> last_scan_ns{0};    // CLOCK_MONOTONIC of the newest slice
  std::atomic<double> last_scan_stamp_s{0.0};   // its start, LiDAR clock
  // CLOCK_MONOTONIC when the mapper last refused a slice outside the pose
  // history (0: never): the LiDAR and odometry clocks disagree.
  std::atomic<std::int64_t> clock_mismatch_ns{0};
  // A parked robot / bench: the one pose never goes stale. Cleared by the
  // odometry input when real odometry arrives.
  std::atomic<bool> static_pose{false};
};

// Published by the control cycle for the status line and telemetry.
struct ControlStatus {
  std::atomic<DriveState> state{DriveState::kNoGoal};
  std::atomic<std::uint64_t> cycles{0};
  std::atomic<std::uint64_t> plans{0};
  std::atomic<std::uint64_t> plans_infeasible{0};
  std::atomic<std::uint64_t> stops_commanded{0};
  std::atomic<std::uint64_t> rejected_inputs{0};
  std::atomic<std::uint64_t> unsent_commands{0};      // no wheel sink configured
  std::atomic<std::uint64_t> pose_read_contended{0};  // history lapped the reader
  std::atomic<double> left_mps{0.0};
  std::atomic<double> right_mps{0.0};
  std::atomic<int> feasible_samples{0};
  std::atomic<std::int64_t> last_plan_ns{0};
  rt::LatencyHistogram plan_ns;

  template <class V>
  void visit(V& v) const {
    v.counter("control", "cycles", cycles.load(), "cycles", "control cycles run");
    v.counter("control", "plans", plans.load(), "plans", "planning cycles");
    v.counter("control", "plans_infeasible", plans_infeasible.load(), "plans",
              "every rollout infeasible");
    v.counter("control", "stops_commanded", stops_commanded.load(), "cycles",
              "cycles in a controlled stop");
    v.counter("control", "rejected_inputs", rejected_inputs.load(), "inputs",
              "non-finite goals refused");
    v.counter("control", "unsent_commands", unsent_commands.load(), "cycles",
              "commands computed without a wheel sink");
    v.counter("control", "pose_read_contended", pose_read_contended.load(), "reads",
              "pose history lapped the control cycle");
  }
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
  void publish_snapshot(const rt::CycleInfo& info, DriveState state, WheelSpeeds cmd,
                        bool planned) noexcept;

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
  bool sent_ = false;
  OdomSample pose_;  // the newest sample taken from the history
};

}  // namespace ramp::app
