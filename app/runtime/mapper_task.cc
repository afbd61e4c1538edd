#include "app/runtime/mapper_task.hpp"

#include <algorithm>
#include <cmath>
#include <span>

#include "app/runtime/pose_provider.hpp"
#include "ramp/rt/monotonic_clock.hpp"

namespace ramp::app {
namespace {
// A rate in Hz as a period, 0 (off) when the output is not connected.
std::int64_t period_ns_if(bool connected, double rate_hz) {
  return connected && rate_hz > 0.0 ? static_cast<std::int64_t>(1e9 / rate_hz) : 0;
}
}  // namespace

MapperTask::MapperTask(const Settings& settings, MapperPorts ports)
    : map_(map_params(settings)),
      ports_(std::move(ports)),
      thread_{.name = "ramp-map",
              .cpu = settings.runtime.mapper_cpu,
              .fifo_priority = settings.runtime.mapper_priority},
      sensor_in_base_(extrinsics_pose(settings.lidar.extrinsics)),
      tolerance_s_(settings.watchdog.pose_timeout_s),
      odometry_stale_ns_(static_cast<std::int64_t>(0.5 * settings.watchdog.pose_timeout_s * 1e9)),
      telemetry_period_ns_(
          period_ns_if(ports_.map_telemetry.connected(), settings.dds.map_rate_hz)),
      scan_period_ns_(period_ns_if(ports_.scan.connected(), settings.dds.scan_rate_hz)),
      scan_decimation_(static_cast<std::size_t>(settings.dds.scan_decimation)) {
  ports_.map.init([this](MapSnapshot& m) { map_.prepare(m); });
  if (telemetry_period_ns_ != 0) {
    ports_.map_telemetry.init([this](core::TerrainMap& m) { map_.prepare(m); });
  }
  if (scan_period_ns_ != 0) {
    const auto n = static_cast<std::size_t>(settings.dds.scan_max_points);
    ports_.scan.init([n](ScanSnapshot& s) { s.points.resize(n); });
  }
}

std::size_t MapperTask::drain() noexcept {
  std::size_t n = 0;
  for (SliceBuffer* b = ports_.slices.take(); b != nullptr; b = ports_.slices.take(), ++n) {
    process(*b);
    ports_.slices.release(b);
  }
  return n;
}

void MapperTask::run(const std::atomic<bool>& stop) noexcept {
  while (!stop.load(std::memory_order_acquire)) {
    if (drain() == 0) rt::sleep_until_ns(rt::monotonic_now_ns() + 1'000'000);
  }
}

// A clear is answered (MapSnapshot::clears) once a whole turn after it is in
// the map, as at start-up the robot never plans on a part of a turn: the
// third turn (scan_start_s) seen after the clear has begun, so the second
// one is complete.
void MapperTask::apply_clear(const SliceBuffer& slice) noexcept {
  if (!ports_.map_clears.connected()) return;
  const std::uint64_t asked = ports_.map_clears.load();
  if (asked != clears_) {
    map_.clear();
    clears_ = asked;
    turns_since_clear_ = 0;
    clear_turn_s_ = NAN;  // the first slice after the clear starts a turn
    ++counters_.map_clears;
  }
  if (clears_answered_ == clears_ || slice.scan_start_s == clear_turn_s_) return;
  clear_turn_s_ = slice.scan_start_s;
  if (++turns_since_clear_ >= 3) clears_answered_ = clears_;
}

// The data-clock times of a slice's oldest and newest point (its scan's
// start for an empty slice): the poses it needs, and the stamp of a map
// containing it.
MapperTask::PointTimes MapperTask::point_times(const SliceBuffer& slice) noexcept {
  float lo = INFINITY, hi = -INFINITY;
  for (std::size_t i = 0; i < slice.count; ++i) {
    lo = std::min(lo, slice.points[i].time_s);
    hi = std::max(hi, slice.points[i].time_s);
  }
  if (slice.count == 0) lo = hi = 0.0f;
  return {slice.scan_start_s + lo, slice.scan_start_s + hi};
}

int MapperTask::sensor_poses_for(const SliceBuffer& slice, PointTimes times) noexcept {
  std::size_t n = 0;
  std::span<core::StampedPose> out(sensor_poses_);
  if (ports_.static_pose.load()) {
    OdomSample s;
    if (ports_.poses.latest(s) == ReadStatus::kOk) out[n++] = {slice.scan_start_s, s.pose};
  } else {
    const double t0 = times.first_s, t1 = times.last_s;
    const ReadStatus st = ports_.poses.window(t0, t1, out, n);
    if (st == ReadStatus::kContended) {
      ++counters_.pose_read_contended;
    }
    if (n > 0 && (st == ReadStatus::kBefore || st == ReadStatus::kAfter)) {
      // Odometry lags the LiDAR a little; much more means another clock.
      if (t0 < out[0].stamp_s - tolerance_s_) return kClockMismatch;
      if (t1 > out[n - 1].stamp_s + tolerance_s_) {
        return odometry_stale_at(slice) ? kAfterStaleOdometry : kClockMismatch;
      }
      ++counters_.slices_pose_clamped;
    }
  }
  for (std::size_t i = 0; i < n; ++i) out[i].pose = compose(out[i].pose, sensor_in_base_);
  return static_cast<int>(n);
}

bool MapperTask::odometry_stale_at(const SliceBuffer& slice) const noexcept {
  OdomSample newest;
  const ReadStatus st = ports_.poses.latest(newest);
  if (st == ReadStatus::kContended) return false;  // being written: it is not stale
  return st != ReadStatus::kOk || slice.received_ns - newest.received_ns > odometry_stale_ns_;
}

void MapperTask::process(const SliceBuffer& slice) noexcept {
  apply_clear(slice);
  ports_.last_scan_stamp_s.store(slice.scan_start_s, std::memory_order_relaxed);
  const PointTimes times = point_times(slice);
  const int n = sensor_poses_for(slice, times);
  if (n == kAfterStaleOdometry) {
    ++counters_.slices_after_odometry;  // the control cycle already says "odometry stale"
    return;
  }
  if (n < 0) {
    ++counters_.slices_clock_mismatch;
    ports_.clock_mismatch_ns.store(rt::monotonic_now_ns());
    return;
  }
  collect_scan(slice, n);
  rt::ScopedStageTimer timer(counters_.update);
  const auto status =
      map_.update(slice.slice(), std::span<const core::StampedPose>(sensor_poses_.data(), n));
  ++counters_.updates;
  map_counters_.mirror(map_.counters());
  if (status != core::MapUpdateStatus::kOk) {
    ++counters_.updates_without_pose;
    return;
  }
  if (ports_.arrivals.connected()) ports_.arrivals.record(slice.seq, slice.last_packet_ns);
  newest_stamp_s_ = times.last_s;
  MapSnapshot& out = ports_.map.back();
  if (map_.export_to(out)) {
    out.newest_slice = slice.seq;
    out.newest_stamp_s = newest_stamp_s_;
    out.clears = clears_answered_;
    std::uint64_t free_cells = 0, occupied = 0;
    for (const auto s : out.state) {
      free_cells += s == core::CellState::kFree;
      occupied += s == core::CellState::kOccupied;
    }
    ports_.map.publish();
    if (ports_.mapped_ns.connected()) ports_.mapped_ns.store(rt::monotonic_now_ns());
    ++counters_.published;
    counters_.free_cells.set(free_cells);
    counters_.occupied_cells.set(occupied);
  }
  publish_telemetry(timer.stop());
}

// A second export, at the telemetry rate only: the map copy is the mapper's
// cost, never the control cycle's, and the DDS write happens elsewhere.
void MapperTask::publish_telemetry(std::int64_t now_ns) noexcept {
  if (telemetry_period_ns_ == 0) return;
  if (last_telemetry_ns_ != 0 && now_ns - last_telemetry_ns_ < telemetry_period_ns_) return;
  MapSnapshot& out = ports_.map_telemetry.back();
  if (!map_.export_to(out)) return;
  out.newest_stamp_s = newest_stamp_s_;
  ports_.map_telemetry.publish();
  last_telemetry_ns_ = now_ns;
  ++counters_.published_telemetry;
}

// Viewing only: each kept point takes the sensor pose nearest its own time
// (the map interpolates; a scan for the eye does not need to). A scan is
// whole when a slice of the next one (another scan_start_s) arrives, or when
// a slice says it closes the turn.
void MapperTask::collect_scan(const SliceBuffer& slice, int poses) noexcept {
  if (scan_period_ns_ == 0) return;
  if (scan_open_ && slice.scan_start_s != ports_.scan.back().scan_start_s) close_scan();
  ScanSnapshot& s = ports_.scan.back();
  if (!scan_open_) {
    scan_collecting_ = rt::monotonic_now_ns() >= next_scan_ns_;
    s.count = 0;
    s.truncated = false;
    s.scan_start_s = slice.scan_start_s;
    scan_phase_ = 0;
    scan_open_ = true;
  }
  const auto step = scan_decimation_;
  std::size_t i = scan_phase_;
  if (scan_collecting_ && poses > 0) {
    std::size_t j = 0;
    const auto n = static_cast<std::size_t>(poses);
    for (; i < slice.count; i += step) {
      const core::LidarPoint& p = slice.points[i];
      const double t = slice.scan_start_s + p.time_s;
      while (j + 1 < n &&
             std::abs(sensor_poses_[j + 1].stamp_s - t) <= std::abs(sensor_poses_[j].stamp_s - t)) {
        ++j;
      }
      while (j > 0 &&
             std::abs(sensor_poses_[j - 1].stamp_s - t) < std::abs(sensor_poses_[j].stamp_s - t)) {
        --j;
      }
      const core::Pose3& pose = sensor_poses_[j].pose;
      const Eigen::Vector3d q =
          pose.rotation * Eigen::Vector3d(p.x_m, p.y_m, p.z_m) + pose.translation_m;
      if (!q.allFinite() || !std::isfinite(p.intensity)) continue;
      if (s.count >= s.points.size()) {
        s.truncated = true;
        ++counters_.scan_points_dropped;
        continue;
      }
      s.points[s.count++] = {static_cast<float>(q.x()), static_cast<float>(q.y()),
                             static_cast<float>(q.z()), p.intensity};
    }
  } else {
    while (i < slice.count) i += step;
  }
  scan_phase_ = i - slice.count;
  s.newest_slice = slice.seq;
  if (slice.closes_scan) close_scan();
}

void MapperTask::close_scan() noexcept {
  scan_open_ = false;
  if (!scan_collecting_ || ports_.scan.back().count == 0) return;
  ports_.scan.publish();
  ++counters_.published_scans;
  next_scan_ns_ = rt::monotonic_now_ns() + scan_period_ns_;
}

}  // namespace ramp::app
