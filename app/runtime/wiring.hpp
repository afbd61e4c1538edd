// The robot side's data-flow graph: every task and the channel ends between
// them, built from the settings without starting a thread. app::Stack starts
// threads on it (stack.cc); the software-in-the-loop bench steps the same
// graph in lockstep with the simulated clock (app/sim/sil.cc). Sizes and
// formulas (slice pool, pose history, planner map reserve) live here only.
//
//   LiDAR input --slices--> mapper --map, arrivals, mapped_ns--> control cycle
//   inputs (odometry, goal) --poses, static pose--> mapper, control cycle; --goal--> control
//   LiDAR input --last_scan_ns--> control (watchdog);  control --map_clears--> mapper
//   mapper, control --views--> telemetry (TelemetryPorts)
#pragma once

#include <cstdint>
#include <memory>

#include "app/config/settings.hpp"
#include "app/runtime/arm_requests.hpp"
#include "app/runtime/control_task.hpp"
#include "app/runtime/flight_recorder.hpp"
#include "app/runtime/lidar_input.hpp"
#include "app/runtime/mapper_task.hpp"
#include "app/runtime/pose_history.hpp"
#include "ramp/core/plan/planner.hpp"
#include "ramp/hal/can/wheel_command.hpp"
#include "ramp/hal/lidar/lidar_driver.hpp"
#include "ramp/rt/channel.hpp"

namespace ramp::app {

// The telemetry thread's ends (app/dds): the views the mapper and the control
// cycle publish. Unconnected when the graph is built without telemetry.
struct TelemetryPorts {
  rt::MailboxReader<ControlSnapshot> control;   // every control cycle
  rt::MailboxReader<MapSnapshot> map;           // at dds.map_rate_hz
  rt::MailboxReader<ScanSnapshot> scan;         // at dds.scan_rate_hz (unconnected: 0)
  rt::MailboxReader<RolloutSnapshot> rollouts;  // at dds.rollouts_rate_hz (unconnected: 0)
};

// The writers of the robot's inputs: the input gate's on a robot
// (input_gate.hpp), the simulator's in SIL.
struct InputEnds {
  PoseWriter poses;                   // odometry -> mapper, control
  rt::MailboxWriter<Goal> goal;       // goal input -> control
  rt::ValueWriter<bool> static_pose;  // a parked robot -> mapper, control
};

struct WiringOptions {
  bool telemetry = false;       // the views for TelemetryPorts (dds.*_rate_hz)
  bool loop_recording = false;  // a pcap source starts again at its end (benches)
  // Null: settings.lidar's driver (UDP or pcap). Given (the simulator's
  // packets): the caller keeps the LiDAR watchdog's clock (Wiring::scan_clock).
  std::unique_ptr<hal::LidarDriver> lidar_driver;
  hal::WheelCommandSink* wheels = nullptr;  // null: commands computed, counted, not sent
  const ArmRequests* arm = nullptr;         // null: a latched fault holds until restart
  FlightRecorder* recorder = nullptr;       // null: no flight record
};

struct Wiring {
  InputEnds inputs;
  // Connected for a given LiDAR driver only: newest slice, CLOCK_MONOTONIC or
  // the simulated clock (the control cycle's LiDAR watchdog).
  rt::ValueWriter<std::int64_t> scan_clock;
  rt::ValueReader<double> last_scan_stamp_s;  // mapper -> status (LiDAR clock)
  // When the newest slice was mapped (CLOCK_MONOTONIC): the control cycle's
  // phase reference (rt/phase_lock.hpp).
  rt::ValueReader<std::int64_t> mapped_ns;
  TelemetryPorts telemetry;
  std::unique_ptr<LidarInput> lidar;
  std::unique_ptr<MapperTask> mapper;
  std::unique_ptr<core::Planner> planner;  // map reserved for map.size_m
  std::unique_ptr<ControlTask> control;
};

// Configuration time: allocates, may throw. `settings` must outlive the graph.
[[nodiscard]] Wiring build_wiring(const Settings& settings, WiringOptions options);

}  // namespace ramp::app
