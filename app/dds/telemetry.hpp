// The telemetry thread: the only thread that calls dds_write. It takes the
// control cycle's snapshots and the mapper's map copies from their mailboxes
// (so a slow or absent subscriber can never delay a control cycle) and
// publishes, at the configured rates (the topics: output_topics.hpp):
//   <prefix>/map         nav_msgs/OccupancyGrid   depth 1
//   <prefix>/terrain     ramp_msgs/TerrainGrid    depth 1
//   <prefix>/terrain_grid foxglove_msgs/Grid     depth 1 (the same layers, for Foxglove)
//   <prefix>/plan        nav_msgs/Path            depth dds.qos_depth (and below)
//   <prefix>/plan_steps  ramp_msgs/Plan
//   <prefix>/cmd         ramp_msgs/WheelCommand
//   <prefix>/cmd_twist   geometry_msgs/TwistStamped
//   <prefix>/status      ramp_msgs/Status
//   diagnostics          diagnostic_msgs/DiagnosticArray
//   <prefix>/scan        sensor_msgs/PointCloud2  depth 1, dds.scan_rate_hz (0: off)
//   <prefix>/rollouts    sensor_msgs/PointCloud2  depth 1, dds.rollouts_rate_hz (0: off)
// every one reliable and transient-local (Foxglove's reader asks for it).
// Header stamps are in the data's clock, the LiDAR's and odometry's (system
// time on a robot, the capture's in a replay), never this machine's
// monotonic clock: map and terrain carry the time of the newest point they
// contain, scan its turn's start, and everything a control cycle produced
// (plan, plan steps, rollouts, command, status, diagnostics) the stamp of
// the pose it planned from (docs/topics.md "Stamps").
// Snapshots the thread never took are counted as dropped.
// With record.path set it also records every sample it writes and the
// accepted inputs the input thread hands it (InputTap) to MCAP (app/record),
// after its dds_write; a failed recording is counted, never fatal.
#pragma once

#include <atomic>
#include <memory>
#include <thread>
#include <vector>

#include "app/dds/dds_entities.hpp"
#include "app/dds/input_tap.hpp"
#include "app/dds/status_report.hpp"
#include "app/dds/telemetry_sources.hpp"
#include "app/record/recorder.hpp"
#include "geometry_msgs.h"
#include "nav_msgs.h"
#include "ramp_msgs.h"
#include "sensor_msgs.h"

namespace ramp::app::dds {

class Telemetry {
 public:
  // Configuration time: writers and every message buffer, sized for the map
  // and the plan. Reads the views through `ports` (its only channels) and
  // the stack's counters for the status; the stack outlives this object.
  // `inputs`: the accepted inputs to record (connected when record.path is set).
  Telemetry(const Participant& participant, const Stack& stack, TelemetryPorts ports,
            rt::RingReader<InputSample> inputs = {});
  ~Telemetry();
  Telemetry(const Telemetry&) = delete;
  Telemetry& operator=(const Telemetry&) = delete;

  void start();
  void stop() noexcept;
  // One pass of the thread's loop at monotonic time now_ns (exposed for tests).
  void step(std::int64_t now_ns) noexcept;

  [[nodiscard]] TelemetryCounters& counters() noexcept { return counters_; }

 private:
  struct Stream {
    Endpoint ep;
    std::int64_t period_ns = 0;  // 0: off
    std::int64_t next_ns = 0;
    [[nodiscard]] bool due(std::int64_t now_ns) noexcept;
  };
  // A writer of telemetry's, and its recording channel when recording.
  Endpoint output(const Participant& p, const dds_topic_descriptor_t* type,
                  const std::string& ros_name, const QosSpec& qos);
  void write(const Endpoint& ep, const void* msg) noexcept;
  void record(const Endpoint& ep, const void* msg) noexcept;
  void record_inputs() noexcept;
  void publish_map(const MapSnapshot& map) noexcept;
  void publish_cmd(const ControlSnapshot& s) noexcept;
  void publish_plan(const ControlSnapshot& s) noexcept;
  void publish_status(const ControlSnapshot& s) noexcept;
  void publish_scan(const ScanSnapshot& s) noexcept;
  // A control cycle's stamp: its pose's; without a stamped pose (a static
  // pose) the newest scan's start; before any data, the system clock.
  [[nodiscard]] double cycle_time_s(double odom_stamp_s) const noexcept;
  void publish_rollouts(const RolloutSnapshot& r) noexcept;

  const Stack& stack_;
  TelemetryPorts in_;
  std::string frame_;
  Stream map_, terrain_, terrain_grid_, plan_, plan_steps_, cmd_, twist_, status_, diagnostics_;
  Endpoint scan_, rollouts_;  // rate-limited by their writers (mapper, control cycle)
  // Message storage, sized once.
  std::vector<std::int8_t> occupancy_;
  std::vector<float> elevation_, slope_;
  std::vector<std::uint8_t> grid_bytes_;
  std::vector<geometry_msgs_msg_dds__PoseStamped_> path_poses_;
  std::vector<ramp_msgs_msg_dds__PlanStep_> plan_steps_buf_;
  std::vector<std::uint8_t> scan_bytes_, rollout_bytes_;
  std::uint64_t scans_seen_ = 0, rollouts_seen_ = 0;  // mailbox publications accounted for
  StatusReport report_;
  std::uint64_t last_cycle_ = 0;  // of the newest snapshot taken (0: none yet)
  TelemetryCounters counters_;
  // The recording (null: none): a channel per writer, one per recorded input.
  struct RecordedOutput {
    dds_entity_t writer;
    const dds_topic_descriptor_t* type;
    std::uint16_t channel;
  };
  std::unique_ptr<record::Recorder> recorder_;
  std::vector<RecordedOutput> recorded_;
  rt::RingReader<InputSample> inputs_;
  std::uint16_t input_channels_[std::size(kRecordedInputs)] = {};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace ramp::app::dds
