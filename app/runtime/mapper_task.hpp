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
// Except a slice newer than the newest odometry while odometry is stale: that
// is an odometry gap, not another clock. It is not mapped either (there is no
// pose for it) but counted apart (slices_after_odometry), and the control
// cycle keeps "odometry stale", during the gap and after it. Stale here: the
// newest sample arrived more than half of pose_timeout_s before the slice did
// (both arrival times CLOCK_MONOTONIC). Half: a slice is past the tolerance
// once its stamps are pose_timeout_s ahead of the newest sample's, which, at
// the start of a gap, is when the arrivals are pose_timeout_s less the
// odometry's latency apart; a LiDAR on another clock arrives beside fresh
// odometry.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>

#include "app/config/settings.hpp"
#include "app/runtime/map_snapshot.hpp"
#include "app/runtime/pose_history.hpp"
#include "app/runtime/slice_pool.hpp"
#include "app/runtime/view_snapshots.hpp"
#include "ramp/core/map/rolling_terrain_map.hpp"
#include "ramp/rt/channel.hpp"
#include "ramp/rt/counter.hpp"
#include "ramp/rt/latency_histogram.hpp"
#include "ramp/rt/stage_timer.hpp"
#include "ramp/rt/thread_setup.hpp"

namespace ramp::app {

struct MapperCounters {
  rt::Counter updates;
  rt::Counter updates_without_pose;
  rt::Counter published;
  rt::Counter published_telemetry;
  rt::Counter published_scans;
  rt::Counter scan_points_dropped;    // kept by the decimation, beyond dds.scan_max_points
  rt::Counter slices_clock_mismatch;  // outside the pose history: not mapped
  rt::Counter slices_after_odometry;  // newer than odometry that is stale: not mapped
  rt::Counter slices_pose_clamped;    // partly outside, within tolerance
  rt::Counter pose_read_contended;
  rt::Counter map_clears;  // after odometry jumps
  rt::Counter free_cells;  // of the last published map (gauge)
  rt::Counter occupied_cells;
  rt::StageTiming update;  // one slice's update and map export

  template <class V>
  void visit(V& v) const {
    v.counter("updates", updates, "slices", "map updates");
    v.counter("updates_without_pose", updates_without_pose, "slices",
              "slices with no odometry yet");
    v.counter("published", published, "maps", "maps handed to the planner");
    v.counter("published_telemetry", published_telemetry, "maps", "maps handed to telemetry");
    v.counter("published_scans", published_scans, "scans", "decimated scans handed to telemetry");
    v.counter("scan_points_dropped", scan_points_dropped, "points",
              "decimated scan points beyond dds.scan_max_points");
    v.counter("slices_clock_mismatch", slices_clock_mismatch, "slices",
              "slices outside the odometry history (clocks disagree), not mapped");
    v.counter("slices_after_odometry", slices_after_odometry, "slices",
              "slices newer than the newest odometry while it is stale (odometry gap), not "
              "mapped");
    v.counter("slices_pose_clamped", slices_pose_clamped, "slices",
              "slices partly past the newest odometry (held pose)");
    v.counter("pose_read_contended", pose_read_contended, "reads",
              "pose history lapped the mapper");
    v.counter("map_clears", map_clears, "clears", "map cleared after an odometry jump");
    v.counter("free_cells", free_cells, "cells", "known free, last map");
    v.counter("occupied_cells", occupied_cells, "cells", "occupied, last map");
  }
};

// The map update's own counters (core::MapCounters, plain fields of the
// mapper thread), copied into single-writer counters after each update.
struct MapUpdateCounters {
  rt::Counter points_in, points_nonfinite, points_too_close, points_over_capacity,
      points_out_of_map, points_pose_clamped, points_ground, points_obstacle, points_other,
      rays_traced, updates_time_backwards, start_ground_cells;

  void mirror(const core::MapCounters& c) noexcept {
    points_in.set(c.points_in);
    points_nonfinite.set(c.points_nonfinite);
    points_too_close.set(c.points_too_close);
    points_over_capacity.set(c.points_over_capacity);
    points_out_of_map.set(c.points_out_of_map);
    points_pose_clamped.set(c.points_pose_clamped);
    points_ground.set(c.points_ground);
    points_obstacle.set(c.points_obstacle);
    points_other.set(c.points_other);
    rays_traced.set(c.rays_traced);
    updates_time_backwards.set(c.updates_time_backwards);
    start_ground_cells.set(c.start_ground_cells);
  }
  template <class V>
  void visit(V& v) const {
    v.counter("points_in", points_in, "points", "points offered to the map");
    v.counter("points_nonfinite", points_nonfinite, "points", "NaN / inf coordinate or time");
    v.counter("points_too_close", points_too_close, "points", "within min_range_m (self-hits)");
    v.counter("points_over_capacity", points_over_capacity, "points",
              "beyond map.max_points in one update");
    v.counter("points_out_of_map", points_out_of_map, "points", "outside the rolling window");
    v.counter("points_pose_clamped", points_pose_clamped, "points",
              "stamp outside the pose history: nearest pose used");
    v.counter("points_ground", points_ground, "points", "ground points");
    v.counter("points_obstacle", points_obstacle, "points", "obstacle points");
    v.counter("points_other", points_other, "points", "below or above the obstacle band");
    v.counter("rays_traced", rays_traced, "rays", "rays traced (raytracing baseline)");
    v.counter("updates_time_backwards", updates_time_backwards, "updates",
              "slice older than the last update: window reset");
    v.counter("start_ground_cells", start_ground_cells, "cells",
              "taken as known ground under the robot at a (re)start (map.start_ground_radius_m)");
  }
};

// What the mapper reads and writes: its place in the data flow.
struct MapperPorts {
  SliceReader slices;                               // from the LiDAR input
  PoseReader poses;                                 // base_link in odom, from odometry
  rt::ValueReader<bool> static_pose;                // one pose for every time
  rt::MailboxWriter<MapSnapshot> map;               // to the control cycle
  rt::ValueWriter<std::int64_t> clock_mismatch_ns;  // to the control cycle's watchdog
  rt::ValueWriter<double> last_scan_stamp_s;        // to the status (LiDAR clock)
  ArrivalWriter arrivals;  // to the control cycle; unconnected: no end-to-end timing
  // To the control thread's phase lock: when the newest map was published
  // (CLOCK_MONOTONIC). Unconnected: none.
  rt::ValueWriter<std::int64_t> mapped_ns;
  // To telemetry; unconnected: no copy. At dds.map_rate_hz / dds.scan_rate_hz
  // (rt/ramp/scan: every n-th point of a whole scan).
  rt::MailboxWriter<MapSnapshot> map_telemetry;
  rt::MailboxWriter<ScanSnapshot> scan;
  // From the control cycle: the map is cleared before the next slice when the
  // count grows (an odometry jump). Unconnected: never cleared, and a control
  // cycle that asked stands for ever: wire it wherever jumps can happen.
  rt::ValueReader<std::uint64_t> map_clears;
};

class MapperTask {
 public:
  // Configuration time: sizes the map and the snapshot buffers.
  MapperTask(const Settings& settings, MapperPorts ports);

  // Thread body: until stop; idles 1 ms when no slice is waiting.
  void run(const std::atomic<bool>& stop) noexcept;
  // Every slice waiting, processed and given back; how many (a lockstep
  // simulation calls this instead of run()). Real-time safe.
  std::size_t drain() noexcept;
  // One slice (exposed for tests). Real-time safe.
  void process(const SliceBuffer& slice) noexcept;

  [[nodiscard]] const MapperCounters& counters() const noexcept { return counters_; }
  // Its thread: runtime.mapper_priority on runtime.mapper_cpu.
  [[nodiscard]] const rt::ThreadAttrs& thread_attrs() const noexcept { return thread_; }

  template <class V>
  void visit(V& v) const {
    v.section("", counters_);
    v.section("update", map_counters_);
  }
  template <class V>
  void visit_timings(V& v) const {
    v.timing("map", counters_.update.ns, counters_.update.last(),
             "one slice: deskew, classify, inflate, memory, terrain, export");
  }

 private:
  // The sensor poses over the slice into sensor_poses_; how many, or
  // kClockMismatch / kAfterStaleOdometry when the slice is outside the history.
  static constexpr int kClockMismatch = -1, kAfterStaleOdometry = -2;
  struct PointTimes {
    double first_s, last_s;
  };
  static PointTimes point_times(const SliceBuffer& slice) noexcept;
  [[nodiscard]] int sensor_poses_for(const SliceBuffer& slice, PointTimes times) noexcept;
  // A slice past the newest odometry: was that odometry stale when the slice
  // arrived (both arrival times are the robot's CLOCK_MONOTONIC)?
  [[nodiscard]] bool odometry_stale_at(const SliceBuffer& slice) const noexcept;
  void publish_telemetry(std::int64_t now_ns) noexcept;
  // Clears the map when the control cycle asked (an odometry jump).
  void apply_clear(const SliceBuffer& slice) noexcept;
  // The slice's decimated points into the scan slot, in the odom frame; a
  // whole scan is published. `poses`: sensor_poses_ in use.
  void collect_scan(const SliceBuffer& slice, int poses) noexcept;
  void close_scan() noexcept;  // publishes the open scan when it was collected

  static constexpr std::size_t kMaxPoses = 128;  // odometry samples over one slice

  core::RollingTerrainMap map_;
  MapperPorts ports_;
  rt::ThreadAttrs thread_;
  core::Pose3 sensor_in_base_;
  double tolerance_s_;
  std::int64_t odometry_stale_ns_;    // half of watchdog.pose_timeout_s
  std::int64_t telemetry_period_ns_;  // 0: off
  std::int64_t scan_period_ns_;       // 0: off
  std::size_t scan_decimation_;
  std::int64_t last_telemetry_ns_ = 0;
  double newest_stamp_s_ = 0.0;  // data clock: the newest point of the newest slice mapped
  std::int64_t next_scan_ns_ = 0;
  std::size_t scan_phase_ = 0;  // index of the next kept point in the next slice
  bool scan_collecting_ = false;
  bool scan_open_ = false;  // a scan is being assembled in the slot

  std::uint64_t clears_ = 0;           // map_clears applied
  std::uint64_t clears_answered_ = 0;  // applied and a whole turn mapped since
  int turns_since_clear_ = 0;
  double clear_turn_s_ = 0.0;  // scan_start_s of the turn last counted
  std::array<core::StampedPose, kMaxPoses> sensor_poses_;
  MapperCounters counters_;
  MapUpdateCounters map_counters_;
};

}  // namespace ramp::app
