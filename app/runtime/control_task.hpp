// The 20 Hz control cycle (ros2_control's read / update / write), in stages:
//   read    the wheel port: activation, feedback, the driver's WheelIo and
//           faults (drive_faults.hpp), re-arm requests
//   take    the newest pose, goal and map; the odometry-jump recovery
//   judge   a pure function of what was taken (drive_judge.hpp): the drive state
//   decide  one MPPI planning cycle from the measured wheel speeds, or a
//           controlled stop with its reason
//   write   the wheel command; the end-to-end timing
//   hand-off the status, the telemetry snapshot and the rollouts
// Runs on the planner's cyclic thread: noexcept, no allocation, no locks (the
// planner's TBB arena does the parallel work).
#pragma once

#include <array>
#include <atomic>
#include <cstdint>

#include "app/config/settings.hpp"
#include "app/runtime/arm_requests.hpp"
#include "app/runtime/control_snapshot.hpp"
#include "app/runtime/controlled_stop.hpp"
#include "app/runtime/drive_faults.hpp"
#include "app/runtime/drive_judge.hpp"
#include "app/runtime/flight_recorder.hpp"
#include "app/runtime/map_snapshot.hpp"
#include "app/runtime/odom_jump.hpp"
#include "app/runtime/pose_history.hpp"
#include "app/runtime/stop_reason.hpp"
#include "app/runtime/view_snapshots.hpp"
#include "ramp/core/plan/planner.hpp"
#include "ramp/core/terrain_map.hpp"
#include "ramp/core/types.hpp"
#include "ramp/hal/can/wheel_command.hpp"
#include "ramp/rt/channel.hpp"
#include "ramp/rt/counter.hpp"
#include "ramp/rt/cyclic_thread.hpp"
#include "ramp/rt/latency_histogram.hpp"
#include "ramp/rt/stage_timer.hpp"
#include "ramp/rt/thread_setup.hpp"

namespace ramp::app {

struct Goal {
  double x_m = 0.0;
  double y_m = 0.0;
  bool active = true;  // false: a cancellation
};

// What the control cycle reads and writes: its place in the data flow.
struct ControlPorts {
  PoseReader poses;                                 // from odometry: base_link in odom
  rt::ValueReader<bool> static_pose;                // a parked robot: the pose never ages
  rt::MailboxReader<Goal> goal;                     // from the goal input
  rt::MailboxReader<MapSnapshot> map;               // from the mapper
  rt::ValueReader<std::int64_t> last_scan_ns;       // newest slice (CLOCK_MONOTONIC), LiDAR input
  rt::ValueReader<std::int64_t> clock_mismatch_ns;  // mapper: LiDAR vs odometry clocks (0: never)
  ArrivalReader arrivals;                           // mapper; unconnected: no end-to-end timing
  rt::MailboxWriter<ControlSnapshot> telemetry;     // to telemetry; unconnected: none
  rt::MailboxWriter<RolloutSnapshot> rollouts;      // to telemetry (dds.rollouts_rate_hz)
  // To the mapper: map clears asked for (after an odometry jump); it answers
  // with MapSnapshot::clears. Unconnected: a jump stops the robot for good.
  rt::ValueWriter<std::uint64_t> map_clears;
  // Re-arm requests (ramp/arm, SIGUSR1). Null: a latched fault holds until restart.
  const ArmRequests* arm = nullptr;
  FlightRecorder* recorder = nullptr;  // every cycle's record; null: none
};

// What the drives reported last (control thread writes, anyone reads): enough
// to name the faulted drive and its fault (hal::format_wheel_fault).
struct WheelReport {
  std::atomic<hal::WheelPhase> phase{hal::WheelPhase::kInactive};
  std::atomic<int> faulted_drive{-1};
  std::atomic<std::uint16_t> error_code{0};
  std::atomic<hal::cia402::DriveState> drive_state{hal::cia402::DriveState::kUnknown};
  std::atomic<bool> heartbeat_fresh{false};
  std::atomic<bool> velocity_fresh{false};
  std::atomic<double> measured_left_mps{0.0}, measured_right_mps{0.0};

  void publish(const hal::WheelFeedback& fb, hal::WheelPhase p) noexcept;
  // The feedback as far as kept here (for hal::format_wheel_fault).
  [[nodiscard]] hal::WheelFeedback feedback() const noexcept;
};

// Published by the control cycle for the status line and telemetry.
struct ControlStatus {
  std::atomic<DriveState> state{DriveState::kNoGoal};
  rt::Counter cycles;
  rt::Counter plans;
  rt::Counter plans_infeasible;
  rt::Counter plans_bad_input;
  rt::Counter stops_commanded;
  rt::Counter rejected_inputs;
  rt::Counter goals_expired;
  rt::Counter unsent_commands;  // no wheel sink configured
  rt::Counter pose_read_contended;
  rt::Counter feedback_used;     // cycles planned from measured wheel speeds
  rt::Counter feedback_missing;  // cycles planned from the last command (feedback stale)
  rt::Counter drive_fault_cycles;
  rt::Counter can_down_cycles;   // link down or drives not up: held stopped
  rt::Counter map_stale_cycles;  // no new map within watchdog.map_timeout_s
  rt::Counter e2e_slices;        // slices whose latency to the wheels was measured
  rt::Counter e2e_unmatched;     // slices reached the wheels but their arrival was overwritten
  rt::Counter wheel_io_errors;   // wheel read() / write() results other than ok
  rt::Counter rearms;            // re-arm requests taken (ramp/arm, SIGUSR1)
  // Episodes of each wheel driver fault (kDriveFaults order).
  std::array<rt::Counter, kDriveFaultKinds> drive_fault_episodes{};
  rt::Counter fault_latched;  // a gauge: 1 while a latched fault waits for a re-arm

  // odom_jump.hpp: jumps seen, and holds released (map cleared, driving on).
  rt::Counter odom_jumps;
  rt::Counter odom_jump_resumes;
  std::atomic<double> left_mps{0.0};
  std::atomic<double> right_mps{0.0};
  std::atomic<int> feasible_samples{0};
  // Samples of the last plan that broke each constraint (core::kViolationNames):
  // why every plan is infeasible, or why only standing still is feasible.
  std::array<std::atomic<int>, core::kViolationKinds> violated_samples{};
  std::atomic<std::int64_t> last_e2e_ns{-1};
  rt::StageTiming plan;       // one MPPI planning cycle
  rt::StageTiming can_write;  // the wheel driver's read + write
  // Last packet of a slice -> the CAN write of the first command planned on a
  // map containing it.
  rt::LatencyHistogram e2e_ns;
  // The same for the newest slice of each new map a command was planned on:
  // the freshest data a command used (with two slices per cycle, every other
  // cycle's newest is the one the phase lock does not follow).
  rt::LatencyHistogram e2e_newest_ns;
  std::atomic<std::int64_t> last_e2e_newest_ns{-1};
  WheelReport wheels;

  template <class V>
  void visit(V& v) const {
    v.counter("cycles", cycles, "cycles", "control cycles run");
    v.counter("plans", plans, "plans", "planning cycles");
    v.counter("plans_infeasible", plans_infeasible, "plans", "every rollout infeasible");
    v.counter("plans_bad_input", plans_bad_input, "plans", "planner refused its input");
    v.counter("stops_commanded", stops_commanded, "cycles", "cycles in a controlled stop");
    v.counter("rejected_inputs", rejected_inputs, "inputs", "non-finite goals refused");
    v.counter("goals_expired", goals_expired, "goals",
              "goals dropped after watchdog.goal_timeout_s");
    v.counter("unsent_commands", unsent_commands, "cycles",
              "commands computed without a wheel sink");
    v.counter("pose_read_contended", pose_read_contended, "reads",
              "pose history lapped the control cycle");
    v.counter("feedback_used", feedback_used, "plans", "planned from measured wheel speeds");
    v.counter("feedback_missing", feedback_missing, "plans",
              "planned from the last command (wheel feedback stale)");
    v.counter("drive_fault_cycles", drive_fault_cycles, "cycles", "held stopped: a drive faulted");
    v.counter("can_down_cycles", can_down_cycles, "cycles",
              "held stopped: CAN link down or drives not up yet");
    v.counter("map_stale_cycles", map_stale_cycles, "cycles",
              "held stopped: no new map within watchdog.map_timeout_s (mapper stalled)");
    v.counter("e2e_slices", e2e_slices, "slices", "slices timed from packet to wheels");
    v.counter("e2e_unmatched", e2e_unmatched, "slices",
              "slices that reached the wheels without a recorded arrival");
    v.counter("odom_jumps", odom_jumps, "samples",
              "odometry jumps: farther than the wheel speeds allow + watchdog.odom_jump_m");
    v.counter("odom_jump_resumes", odom_jump_resumes, "holds",
              "odometry consistent again after a jump: map cleared, driving on");
    v.counter("wheel_io_errors", wheel_io_errors, "calls",
              "wheel driver read / write results other than ok");
    v.counter("rearms", rearms, "requests", "re-arm requests taken (ramp/arm, SIGUSR1)");
    v.counter("fault_latched", fault_latched, "",
              "1 while a latched wheel fault waits for a re-arm (ramp/arm, SIGUSR1)");
    for (std::size_t i = 0; i < kDriveFaults.size(); ++i) {
      v.counter(kDriveFaults[i].counter, drive_fault_episodes[i], "episodes",
                kDriveFaults[i].meaning);
    }
  }
  template <class V>
  void visit_timings(V& v) const {
    v.timing("plan", plan.ns, plan.last(), "one MPPI planning cycle");
    v.timing("can_write", can_write.ns, can_write.last(), "wheel driver read + write of one cycle");
    v.timing("e2e", e2e_ns, last_e2e_ns.load(std::memory_order_relaxed),
             "last packet of a slice -> first CAN write planned on a map containing it");
    v.timing("e2e_newest", e2e_newest_ns, last_e2e_newest_ns.load(std::memory_order_relaxed),
             "the same for the newest slice of each new map planned on (the freshest data used)");
  }
};

class ControlTask final : public rt::CyclicTask {
 public:
  // `wheels` may be null (a replay without CAN): commands are then counted as
  // unsent. Planner and wheels outlive the task. A connected rollouts end is
  // sized here and fed at dds.rollouts_rate_hz.
  ControlTask(const Settings& settings, ControlPorts ports, core::Planner& planner,
              hal::WheelCommandSink* wheels);
  void on_cycle(const rt::CycleInfo& info) noexcept override;
  [[nodiscard]] const ControlStatus& status() const noexcept { return status_; }
  // Its cyclic thread: runtime.planner_priority on runtime.planner_cpu, at planner.rate_hz.
  [[nodiscard]] const rt::ThreadAttrs& thread_attrs() const noexcept { return thread_; }
  [[nodiscard]] std::int64_t period_ns() const noexcept { return period_ns_; }
  // The map the last cycle took (its mailbox end's value): the control
  // thread's, or a lockstep caller's between cycles (the simulator).
  [[nodiscard]] const MapSnapshot& map_in_use() const noexcept { return ports_.map.front(); }
  // SIGTERM (any thread): from the next cycle on a controlled stop at
  // watchdog.stop_decel_mps2 with reason "shutdown"; ramped_down() once the
  // command written is zero. The caller then deactivates the drives.
  void request_shutdown() noexcept { shutdown_.store(true, std::memory_order_relaxed); }
  [[nodiscard]] bool ramped_down() const noexcept {
    return ramped_down_.load(std::memory_order_acquire);
  }

 private:
  // Stages of one cycle, in order.
  [[nodiscard]] DriveState read_wheels(std::int64_t now_ns) noexcept;
  [[nodiscard]] CycleInputs take_inputs(std::int64_t now_ns, DriveState wheels) noexcept;
  [[nodiscard]] WheelSpeeds decide(DriveState& state) noexcept;
  void write_wheels(WheelSpeeds& cmd, bool planned) noexcept;
  void hand_off(const rt::CycleInfo& info, DriveState state, WheelSpeeds cmd,
                bool planned) noexcept;
  // Parts of the stages.
  void take_goal(std::int64_t now_ns) noexcept;
  void offer_pose_to_jump_recovery() noexcept;
  void count_state(DriveState state) noexcept;
  [[nodiscard]] WheelSpeeds plan(DriveState& state) noexcept;
  void time_end_to_end(std::int64_t written_ns) noexcept;
  // The cycle into the flight recorder (control_task_record.cc).
  void record_flight(const rt::CycleInfo& info, DriveState state, WheelSpeeds cmd,
                     bool planned) noexcept;
  void publish_snapshot(const rt::CycleInfo& info, DriveState state, WheelSpeeds cmd,
                        bool planned) noexcept;
  void publish_rollouts(const rt::CycleInfo& info) noexcept;

  // Fixed at start-up.
  struct Limits {
    JudgeLimits judge;
    double period_s;
    double stop_decel_mps2;             // watchdog.stop_decel_mps2
    double infeasible_stop_decel_mps2;  // vehicle.brake_decel_mps2()
    double goal_timeout_s;
  };
  // The wheel port and what the read stage keeps of it.
  struct WheelSide {
    hal::WheelCommandSink* sink;
    DriveFaultMonitor faults;
    hal::WheelFeedback fb;
    std::uint64_t arms_taken = 0;
    bool activated = false;
    bool up_once = false;  // the drives were operational at least once
  };
  // What the take stage holds between cycles.
  struct Taken {
    OdomSample pose;  // the newest sample taken from the history
    bool have_pose = false;
    bool have_goal = false;
    bool goal_expired = false;
    bool have_map = false;
    std::int64_t goal_since_ns = 0;
    std::int64_t map_taken_ns = 0;  // when the newest map was taken (this cycle's clock)
  };
  // The rollouts hand-off at dds.rollouts_rate_hz.
  struct Rollouts {
    std::int64_t period_ns;  // 0: off
    int count, step_stride;
    std::int64_t next_ns = 0;
  };

  const Limits limits_;
  Rollouts rollouts_;
  ControlPorts ports_;
  rt::ThreadAttrs thread_;
  std::int64_t period_ns_;
  core::Planner& planner_;
  WheelSide wheels_;
  Taken taken_;
  OdomJumpRecovery odom_jump_;
  ControlStatus status_;
  WheelSpeeds last_cmd_;
  std::uint64_t timed_slice_ = 0;  // newest slice already timed end to end
  bool sent_ = false;
  std::atomic<bool> shutdown_{false};
  std::atomic<bool> ramped_down_{false};
};

}  // namespace ramp::app
