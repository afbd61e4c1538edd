// The running robot stack: every thread of `ramp run` / `ramp replay` and the
// data between them. Construction allocates and may throw (configuration
// time); after start() the control path only passes data through rt
// mailboxes and rings.
//
//   lidar thread --slice pool--> mapper thread --map mailbox--> control thread --> CAN
//   (UDP / pcap)                 (RollingTerrainMap)            (MPPI, 20 Hz)
//            odometry --input gate--> pose history --^-------------------^   ^ goal mailbox
//   control cycle --snapshot mailbox--> telemetry (app/dds, its own thread)
#pragma once

#include <atomic>
#include <memory>
#include <optional>
#include <string>

#include "app/config/settings.hpp"
#include "app/runtime/control_task.hpp"
#include "app/runtime/input_gate.hpp"
#include "app/runtime/lidar_input.hpp"
#include "app/runtime/mapper_task.hpp"
#include "app/runtime/slice_pool.hpp"
#include "ramp/core/plan/planner.hpp"
#include "ramp/hal/can/wheel_command.hpp"
#include "ramp/rt/cyclic_thread.hpp"
#include "ramp/rt/thread_setup.hpp"

namespace ramp::app {

struct PlanarPose {
  double x_m = 0.0, y_m = 0.0, yaw_rad = 0.0;
};

struct StackOptions {
  bool use_can = true;                    // false: commands are computed, counted, not sent
  std::optional<PlanarPose> static_pose;  // a parked robot (replay, bench): fixed odometry
  std::optional<Goal> goal;               // set at start (else from the goal input)
  bool stop_at_end_of_recording = true;   // replay: return once the pcap is drained
  bool telemetry = false;  // the mapper also exports maps for telemetry (dds.map_rate_hz)
};

class Stack {
 public:
  Stack(const Settings& settings, const StackOptions& options);
  ~Stack();
  Stack(const Stack&) = delete;
  Stack& operator=(const Stack&) = delete;

  void start();
  // Main thread: prints a status line every status_period_s until SIGINT /
  // SIGTERM, duration_s (0: forever) or the end of a recording. Returns the
  // exit status.
  int run_until_shutdown(double duration_s, double status_period_s);
  void stop();
  [[nodiscard]] std::string status_line() const;
  [[nodiscard]] std::string final_report() const;

  ControlInputs& inputs() noexcept { return inputs_; }
  [[nodiscard]] const ControlInputs& inputs_view() const noexcept { return inputs_; }
  // The odometry/goal input's end: one input thread only (see input_gate.hpp).
  InputGate& input_gate() noexcept { return *gate_; }
  [[nodiscard]] const InputCounters& input_counters() const noexcept { return gate_->counters(); }
  [[nodiscard]] const rt::CyclicStats& control_cycle_stats() const noexcept {
    return control_thread_->stats();
  }
  [[nodiscard]] const hal::LidarDriver& lidar_driver() const noexcept { return lidar_->driver(); }
  [[nodiscard]] const hal::WheelCommandSink* wheels() const noexcept { return wheels_.get(); }
  [[nodiscard]] const Settings& settings() const noexcept { return settings_; }
  [[nodiscard]] const ControlStatus& control_status() const noexcept { return control_->status(); }
  [[nodiscard]] const MapperCounters& mapper_counters() const noexcept {
    return mapper_->counters();
  }
  [[nodiscard]] const LidarInputCounters& lidar_counters() const noexcept {
    return lidar_->counters();
  }

 private:
  Settings settings_;
  StackOptions options_;
  rt::SetupMode mode_;
  ControlInputs inputs_;
  std::unique_ptr<InputGate> gate_;
  SlicePool pool_;
  std::unique_ptr<LidarInput> lidar_;
  std::unique_ptr<MapperTask> mapper_;
  std::unique_ptr<core::Planner> planner_;
  std::unique_ptr<hal::WheelCommandSink> wheels_;
  std::unique_ptr<ControlTask> control_;
  std::unique_ptr<rt::CyclicThread> control_thread_;
  std::unique_ptr<rt::RtThread> lidar_thread_, mapper_thread_;
  std::atomic<bool> stop_inputs_{false};
  bool started_ = false;
};

}  // namespace ramp::app
