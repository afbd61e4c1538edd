// The running robot stack: every thread of `ramp run` / `ramp replay` and the
// channels between them. Construction allocates and may throw (configuration
// time); after start() the control path only passes data through the
// channels' one-direction ends (rt/channel.hpp).
//
//   LiDAR input --slices--> mapper --map--> control cycle --write/read--> CAN drives
//   (UDP / pcap)            (RollingTerrainMap)  (MPPI in a TBB arena, 20 Hz)
//   odometry/goal input --poses--> mapper, control cycle;  --goal--> control cycle
//   mapper, control cycle --views--> telemetry (app/dds, its own thread)
//
// Each task takes exactly the ends it uses in its constructor (LidarInput,
// MapperPorts, ControlPorts, InputGate, TelemetryPorts): the wiring table in
// stack.cc is the picture above, one line per channel.
#pragma once

#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/config/settings.hpp"
#include "app/runtime/arm_requests.hpp"
#include "app/runtime/control_task.hpp"
#include "app/runtime/flight_recorder.hpp"
#include "app/runtime/input_gate.hpp"
#include "app/runtime/lidar_input.hpp"
#include "app/runtime/mapper_task.hpp"
#include "app/runtime/wiring.hpp"
#include "ramp/core/plan/planner.hpp"
#include "ramp/hal/can/wheel_command.hpp"
#include "ramp/rt/channel.hpp"
#include "ramp/rt/counter.hpp"
#include "ramp/rt/cpu_dma_latency.hpp"
#include "ramp/rt/cyclic_thread.hpp"
#include "ramp/rt/tbb_worker_setup.hpp"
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
  bool telemetry = false;       // the mapper also exports maps for telemetry (dds.map_rate_hz)
  bool loop_recording = false;  // replay: start the pcap again at its end (benches)
  // Where lidar.extrinsics came from (tf.lidar_mount_from_tf), for the status.
  std::string lidar_mount = "lidar.extrinsics (config)";
};

// The real-time set-up's outcome, as counters (written by the main thread).
struct RuntimeCounters {
  rt::Counter planner_workers_configured;
  rt::Counter planner_worker_refusals;
  rt::Counter cpu_dma_latency_granted;  // 1 while /dev/cpu_dma_latency is held

  template <class V>
  void visit(V& v) const {
    v.counter("planner_workers_configured", planner_workers_configured, "threads",
              "TBB workers given the planner workers' priority and CPU set");
    v.counter("planner_worker_refusals", planner_worker_refusals, "refusals",
              "TBB worker set-up steps the machine refused");
    v.counter("cpu_dma_latency_granted", cpu_dma_latency_granted, "",
              "1: /dev/cpu_dma_latency held at runtime.cpu_dma_latency_us");
  }
};

class Stack {
 public:
  Stack(const Settings& settings, const StackOptions& options);
  ~Stack();
  Stack(const Stack&) = delete;
  Stack& operator=(const Stack&) = delete;

  // Throws rt::SetupError when --rt strict set-up fails.
  void start();
  // Main thread: prints a status line every status_period_s until SIGINT /
  // SIGTERM, duration_s (0: forever), the end of a recording, a LiDAR read
  // error or a drive fault that stays. Returns the exit status (exit_code.hpp).
  int run_until_shutdown(double duration_s, double status_period_s);
  void stop();
  // Main thread (they remember the counters of the previous line).
  [[nodiscard]] std::string status_line();
  [[nodiscard]] std::string final_report() const;
  // Why run_until_shutdown returned non-zero ("" otherwise).
  [[nodiscard]] const std::string& failure() const noexcept { return failure_; }

  // Every counter struct the stack keeps, as one visit() description
  // (rt/counter_schema.hpp walks it): v.section(name, struct) per component.
  template <class V>
  void visit(V& v) const {
    v.section("lidar", *graph_.lidar);
    v.section("mapper", *graph_.mapper);
    v.section("control", graph_.control->status());
    v.section("cycle", control_thread_->stats());
    gate_->counters().visit(v);  // sections odom, goal
    if (wheels_) {
      v.section("can", wheels_->counters());
      if (const auto* bus = wheels_->transport_counters()) v.section("can.bus", *bus);
    }
    v.section("runtime", runtime_counters_);
    v.section("flight_recorder", recorder_->counters());
  }
  // Every timed stage: v.timing(name, histogram, last_ns, meaning).
  template <class V>
  void visit_timings(V& v) const {
    graph_.lidar->visit_timings(v);
    graph_.mapper->visit_timings(v);
    graph_.control->status().visit_timings(v);
    const auto& cs = control_thread_->stats();
    v.timing("wakeup", cs.wakeup_latency_ns, -1, "control cycle wake-up lateness");
    v.timing("loop", cs.loop_time_ns, -1, "control cycle loop time");
  }

  // The telemetry ends, handed out once (options.telemetry); a second call throws.
  [[nodiscard]] TelemetryPorts take_telemetry_ports();
  // The newest slice's start, LiDAR clock (any thread).
  [[nodiscard]] double last_scan_stamp_s() const noexcept {
    return graph_.last_scan_stamp_s.load();
  }
  // The odometry/goal input's end: one input thread only (see input_gate.hpp).
  InputGate& input_gate() noexcept { return *gate_; }
  [[nodiscard]] const InputCounters& input_counters() const noexcept { return gate_->counters(); }
  [[nodiscard]] const rt::CyclicStats& control_cycle_stats() const noexcept {
    return control_thread_->stats();
  }
  [[nodiscard]] const hal::LidarDriver& lidar_driver() const noexcept {
    return graph_.lidar->driver();
  }
  [[nodiscard]] const hal::WheelCommandSink* wheels() const noexcept { return wheels_.get(); }
  [[nodiscard]] const Settings& settings() const noexcept { return settings_; }
  [[nodiscard]] const StackOptions& options() const noexcept { return options_; }
  [[nodiscard]] const ControlStatus& control_status() const noexcept {
    return graph_.control->status();
  }
  [[nodiscard]] const MapperCounters& mapper_counters() const noexcept {
    return graph_.mapper->counters();
  }
  [[nodiscard]] const LidarInputCounters& lidar_counters() const noexcept {
    return graph_.lidar->counters();
  }
  // "left drive (node 1): fault, error 0x2310 (current)", the link state, or "".
  [[nodiscard]] std::string wheel_text() const;

 private:
  void apply_presets();
  [[nodiscard]] int check_failures();
  void refresh_runtime_counters() noexcept;

  // Waits (bounded) for the control cycle's shutdown stop to reach zero.
  void ramp_down() noexcept;

  Settings settings_;
  StackOptions options_;
  rt::SetupMode mode_;
  ArmRequests arm_;  // ramp/arm (the gate) and SIGUSR1 (check_failures)
  std::unique_ptr<InputGate> gate_;
  std::unique_ptr<hal::WheelCommandSink> wheels_;
  std::unique_ptr<FlightRecorder> recorder_;
  Wiring graph_;  // the tasks and their channels (wiring.hpp)
  std::unique_ptr<rt::TbbWorkerSetup> planner_workers_;  // on graph_.planner's arena
  std::unique_ptr<rt::CyclicThread> control_thread_;
  std::unique_ptr<rt::RtThread> lidar_thread_, mapper_thread_;
  std::optional<rt::CpuDmaLatency> dma_latency_;
  RuntimeCounters runtime_counters_;
  std::optional<TelemetryPorts> telemetry_ports_;
  std::vector<std::uint64_t> last_values_;  // status line: counters at the previous line
  std::string failure_;
  std::atomic<bool> stop_inputs_{false};
  bool started_ = false;
};

}  // namespace ramp::app
