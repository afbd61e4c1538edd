#include "app/runtime/wiring.hpp"

#include <cmath>
#include <utility>

#include "app/runtime/slice_pool.hpp"

namespace ramp::app {
namespace {

// Slices of two turns at the configured slice width, plus slack: the mapper
// may fall a turn behind before the LiDAR input drops a slice.
std::size_t pool_buffers(const Settings& s) {
  return static_cast<std::size_t>(2.0 * 360.0 / s.lidar.slice_deg) + 4;
}

// Both ends of a viewing output, or two unconnected ends when it is off.
template <class T>
rt::MailboxEnds<T> mailbox_if(bool on) {
  return on ? rt::make_mailbox<T>() : rt::MailboxEnds<T>{};
}

std::unique_ptr<core::Planner> make_planner(const Settings& s) {
  auto planner = std::make_unique<core::Planner>(s.planner, s.vehicle, s.risk);
  const int cells = static_cast<int>(std::lround(s.map.size_m / s.map.resolution_m));
  planner->reserve_map(cells, cells);
  return planner;
}

std::unique_ptr<LidarInput> make_lidar_input(const Settings& s, WiringOptions& options,
                                             SliceWriter slices,
                                             rt::ValueEnds<std::int64_t>& scan_ns,
                                             rt::ValueWriter<std::int64_t>& scan_clock) {
  if (!options.lidar_driver) {
    return std::make_unique<LidarInput>(s.lidar, s.runtime, std::move(slices),
                                        std::move(scan_ns.writer), options.loop_recording);
  }
  scan_clock = std::move(scan_ns.writer);
  return std::make_unique<LidarInput>(std::move(options.lidar_driver), std::move(slices),
                                      rt::ValueWriter<std::int64_t>{});
}

}  // namespace

Wiring build_wiring(const Settings& settings, WiringOptions options) {
  const DdsParams& dds = settings.dds;
  const bool views = options.telemetry;
  // The channels, one line each: writer -> reader(s).
  auto slices = make_slice_pool(pool_buffers(settings),  // LiDAR -> mapper
                                static_cast<std::size_t>(settings.map.max_points));
  auto scan_ns = rt::make_value<std::int64_t>(0);  // LiDAR -> control (LiDAR watchdog)
  auto poses = make_pose_history(                  // odometry -> mapper, control
      static_cast<std::size_t>(dds.pose_history_size));
  auto static_pose = rt::make_value<bool>(false);      // odometry -> mapper, control
  auto goal = rt::make_mailbox<Goal>();                // goal input -> control
  auto map = rt::make_mailbox<MapSnapshot>();          // mapper -> control
  auto mismatch_ns = rt::make_value<std::int64_t>(0);  // mapper -> control (clock watchdog)
  auto arrivals = make_slice_arrivals();               // mapper -> control (e2e timing)
  auto mapped_ns = rt::make_value<std::int64_t>(0);    // mapper -> control thread (phase)
  auto map_clears = rt::make_value<std::uint64_t>(0);  // control -> mapper (odometry jump)
  auto scan_stamp = rt::make_value<double>(0.0);       // mapper -> status
  auto map_view = mailbox_if<MapSnapshot>(views && dds.map_rate_hz > 0.0);     // -> telemetry
  auto scan_view = mailbox_if<ScanSnapshot>(views && dds.scan_rate_hz > 0.0);  // -> telemetry
  auto control_view = mailbox_if<ControlSnapshot>(views);                      // -> telemetry
  auto rollouts_view = mailbox_if<RolloutSnapshot>(views && dds.rollouts_rate_hz > 0.0);

  // The tasks, each given exactly its ends.
  Wiring w;
  w.lidar = make_lidar_input(settings, options, std::move(slices.writer), scan_ns, w.scan_clock);
  w.mapper = std::make_unique<MapperTask>(
      settings, MapperPorts{.slices = std::move(slices.reader),
                            .poses = poses.reader.another(),
                            .static_pose = static_pose.reader.another(),
                            .map = std::move(map.writer),
                            .clock_mismatch_ns = std::move(mismatch_ns.writer),
                            .last_scan_stamp_s = std::move(scan_stamp.writer),
                            .arrivals = std::move(arrivals.writer),
                            .mapped_ns = std::move(mapped_ns.writer),
                            .map_telemetry = std::move(map_view.writer),
                            .scan = std::move(scan_view.writer),
                            .map_clears = std::move(map_clears.reader)});
  w.planner = make_planner(settings);
  w.control =
      std::make_unique<ControlTask>(settings,
                                    ControlPorts{.poses = std::move(poses.reader),
                                                 .static_pose = std::move(static_pose.reader),
                                                 .goal = std::move(goal.reader),
                                                 .map = std::move(map.reader),
                                                 .last_scan_ns = std::move(scan_ns.reader),
                                                 .clock_mismatch_ns = std::move(mismatch_ns.reader),
                                                 .arrivals = std::move(arrivals.reader),
                                                 .telemetry = std::move(control_view.writer),
                                                 .rollouts = std::move(rollouts_view.writer),
                                                 .map_clears = std::move(map_clears.writer),
                                                 .arm = options.arm,
                                                 .recorder = options.recorder},
                                    *w.planner, options.wheels);
  w.inputs =
      InputEnds{std::move(poses.writer), std::move(goal.writer), std::move(static_pose.writer)};
  w.last_scan_stamp_s = std::move(scan_stamp.reader);
  w.mapped_ns = std::move(mapped_ns.reader);
  w.telemetry = TelemetryPorts{std::move(control_view.reader), std::move(map_view.reader),
                               std::move(scan_view.reader), std::move(rollouts_view.reader)};
  return w;
}

}  // namespace ramp::app
