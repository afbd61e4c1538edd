// The mapper thread: takes slices as they arrive, looks up the sensor pose
// for the slice's whole time span in the pose history (the map deskews every
// point at its own time from those poses), updates the rolling map and
// publishes the planner's snapshot (and, less often, the telemetry copy).
//
// Clocks: slice times are the LiDAR driver's (packet receive time, or the
// capture's); odometry stamps are the state estimator's. They must be the same
// clock. A slice outside the history by more than watchdog.pose_timeout_s is
// not mapped: it is counted (slices_clock_mismatch) and the control cycle
// stops with "lidar and odometry clocks disagree" instead of smearing the map.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>

#include "app/config/settings.hpp"
#include "app/runtime/pose_history.hpp"
#include "app/runtime/slice_pool.hpp"
#include "ramp/core/map/rolling_terrain_map.hpp"
#include "ramp/rt/latency_histogram.hpp"
#include "ramp/rt/mailbox.hpp"

namespace ramp::app {

struct MapperCounters {
  std::atomic<std::uint64_t> updates{0};
  std::atomic<std::uint64_t> updates_without_pose{0};
  std::atomic<std::uint64_t> published{0};
  std::atomic<std::uint64_t> published_telemetry{0};
  std::atomic<std::uint64_t> slices_clock_mismatch{0};  // outside the pose history: not mapped
  std::atomic<std::uint64_t> slices_pose_clamped{0};    // partly outside, within tolerance
  std::atomic<std::uint64_t> pose_read_contended{0};
  std::atomic<std::uint64_t> free_cells{0};  // of the last published map
  std::atomic<std::uint64_t> occupied_cells{0};
  std::atomic<std::uint64_t> points_ground{0};
  std::atomic<std::uint64_t> points_obstacle{0};
  std::atomic<std::int64_t> last_update_ns{0};
  rt::LatencyHistogram update_ns;

  template <class V>
  void visit(V& v) const {
    v.counter("mapper", "updates", updates.load(), "slices", "map updates");
    v.counter("mapper", "updates_without_pose", updates_without_pose.load(), "slices",
              "slices with no odometry yet");
    v.counter("mapper", "published", published.load(), "maps", "maps handed to the planner");
    v.counter("mapper", "published_telemetry", published_telemetry.load(), "maps",
              "maps handed to telemetry");
    v.counter("mapper", "slices_clock_mismatch", slices_clock_mismatch.load(), "slices",
              "slices outside the odometry history (clocks disagree), not mapped");
    v.counter("mapper", "slices_pose_clamped", slices_pose_clamped.load(), "slices",
              "slices partly past the newest odometry (held pose)");
    v.counter("mapper", "pose_read_contended", pose_read_contended.load(), "reads",
              "pose history lapped the mapper");
    v.counter("mapper", "free_cells", free_cells.load(), "cells", "known free, last map");
    v.counter("mapper", "occupied_cells", occupied_cells.load(), "cells", "occupied, last map");
    v.counter("mapper", "points_ground", points_ground.load(), "points", "ground points");
    v.counter("mapper", "points_obstacle", points_obstacle.load(), "points", "obstacle points");
  }
};

// What the mapper reads and writes besides the slice pool.
struct MapperIo {
  const PoseHistory& poses;              // base_link in odom
  const std::atomic<bool>& static_pose;  // one pose for every time
  rt::Mailbox<core::TerrainMap>& map_out;
  rt::Mailbox<core::TerrainMap>* map_telemetry;  // null: no telemetry copy
  double telemetry_period_s;
  std::atomic<std::int64_t>& clock_mismatch_ns;
  std::atomic<double>& last_scan_stamp_s;
};

class MapperTask {
 public:
  // Configuration time: sizes the map and the snapshot buffers.
  MapperTask(const Settings& settings, SlicePool& pool, const MapperIo& io);

  // Thread body: until stop; idles 1 ms when no slice is waiting.
  void run(const std::atomic<bool>& stop) noexcept;
  // One slice (exposed for tests). Real-time safe.
  void process(const SliceBuffer& slice) noexcept;

  [[nodiscard]] const MapperCounters& counters() const noexcept { return counters_; }

 private:
  // The sensor poses over the slice into sensor_poses_; how many, or -1 when
  // the slice is outside the history (clock mismatch).
  [[nodiscard]] int sensor_poses_for(const SliceBuffer& slice) noexcept;
  void publish_telemetry(std::int64_t now_ns) noexcept;

  static constexpr std::size_t kMaxPoses = 128;  // odometry samples over one slice

  core::RollingTerrainMap map_;
  SlicePool& pool_;
  MapperIo io_;
  core::Pose3 sensor_in_base_;
  double tolerance_s_;
  std::int64_t telemetry_period_ns_;
  std::int64_t last_telemetry_ns_ = 0;
  std::array<core::StampedPose, kMaxPoses> sensor_poses_;
  MapperCounters counters_;
};

}  // namespace ramp::app
