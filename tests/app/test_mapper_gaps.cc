// The mapper across input gaps (app/runtime/mapper_task.hpp), as the HIL
// drills break them (docs/hil.md "Fault drills"), on a synthetic flat ground
// and a robot driving along x at 2.5 m/s:
// - the LiDAR silent for 2 s while odometry goes on: the slices after it are
//   placed at the poses of their own times (the robot 5 m on), flat ground
//   stays free with nothing occupied, and none counts as a clock mismatch;
// - odometry stopped for 2 s while the LiDAR goes on: the slices of the gap
//   have no pose and are not mapped, but they are an odometry gap
//   (slices_after_odometry), not "lidar and odometry clocks disagree"; a LiDAR
//   clock ahead of fresh odometry still is a clock mismatch.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>

#include "app/runtime/mapper_task.hpp"
#include "app/runtime/pose_provider.hpp"

namespace ramp::app {
namespace {

constexpr double kSpeed_mps = 2.5;
constexpr double kSensorHeight_m = 0.85;
constexpr double kSlice_s = 0.025;  // a quarter turn at 10 Hz

std::int64_t ns(double t_s) { return static_cast<std::int64_t>(t_s * 1e9); }

// A mapper on the pose history of a robot at x = kSpeed_mps * t on flat ground
// (odom z = 0), the sensor kSensorHeight_m above base_link. Arrival clocks
// (received_ns) are the stamps, as a robot with no latency would see them.
struct GapRig {
  Settings settings = [] {
    Settings s = default_settings();
    s.map.size_m = 40.0;
    s.lidar.extrinsics = {0.0, 0.0, kSensorHeight_m, 0.0, 0.0, 0.0};
    return s;
  }();
  decltype(make_pose_history(1)) poses = make_pose_history(256);
  decltype(make_slice_pool(1, 1)) pool = make_slice_pool(2, 4096);
  decltype(rt::make_value<bool>(false)) static_pose = rt::make_value<bool>(false);
  decltype(rt::make_mailbox<MapSnapshot>()) map = rt::make_mailbox<MapSnapshot>();
  decltype(rt::make_value<std::int64_t>(0)) mismatch_ns = rt::make_value<std::int64_t>(0);
  decltype(rt::make_value<double>(0.0)) scan_stamp = rt::make_value<double>(0.0);
  MapperTask mapper{settings, MapperPorts{.slices = std::move(pool.reader),
                                          .poses = std::move(poses.reader),
                                          .static_pose = std::move(static_pose.reader),
                                          .map = std::move(map.writer),
                                          .clock_mismatch_ns = std::move(mismatch_ns.writer),
                                          .last_scan_stamp_s = std::move(scan_stamp.writer)}};
  double odom_until_s = -1.0;

  // Odometry at 50 Hz up to t1_s (from where it stopped, or from t0_s).
  void odometry(double t0_s, double t1_s) {
    for (double t = std::max(t0_s, odom_until_s + 0.02); t <= t1_s + 1e-9; t += 0.02) {
      OdomSample o;
      o.stamp_s = t;
      o.received_ns = ns(t);
      o.pose = planar_pose(kSpeed_mps * t, 0.0, 0.0);
      o.vx_mps = kSpeed_mps;
      ASSERT_EQ(poses.writer.push(o), PushStatus::kOk);
      odom_until_s = t;
    }
  }
  // A slice of flat ground from start_s on, points 3-6 m ahead of the sensor
  // and 2 m to each side, each in the sensor frame of its own time; handed
  // over at received_s (its end, unless late).
  SliceBuffer ground_slice(double start_s, double received_s = -1.0) const {
    SliceBuffer b;
    b.points.clear();
    const int nx = 31, ny = 41;
    for (int i = 0; i < nx; ++i) {
      for (int j = 0; j < ny; ++j) {
        const auto k = static_cast<float>(i * ny + j) / static_cast<float>(nx * ny);
        const float t = static_cast<float>(kSlice_s) * k;
        const float ahead = 3.0f + 3.0f * static_cast<float>(i) / (nx - 1);
        b.points.push_back({ahead, -2.0f + 0.1f * static_cast<float>(j),
                            static_cast<float>(-kSensorHeight_m), 1.0f, t, 0, 0, 0});
      }
    }
    b.count = b.points.size();
    b.scan_start_s = start_s;
    b.received_ns = ns(received_s >= 0.0 ? received_s : start_s + kSlice_s);
    return b;
  }
  [[nodiscard]] core::CellState cell_at(double x_m, double y_m) {
    (void)map.reader.try_take();
    const MapSnapshot& m = map.reader.front();
    const int c = static_cast<int>(std::floor((x_m - m.origin_x_m) / m.resolution_m));
    const int r = static_cast<int>(std::floor((y_m - m.origin_y_m) / m.resolution_m));
    return m.contains(c, r) ? m.state[m.index(c, r)] : core::CellState::kUnknown;
  }
};

TEST(MapperGaps, SlicesAfterATwoSecondLidarSilenceAreMappedAtTheirOwnPoses) {
  GapRig rig;
  // Driving and mapping for a second: the ground 3-6 m ahead of the sensor.
  for (double t = 0.0; t < 1.0 - 1e-9; t += kSlice_s) {
    rig.odometry(0.0, t + kSlice_s + 0.02);
    rig.mapper.process(rig.ground_slice(t));
  }
  const double last_start_s = 1.0 - kSlice_s;
  // The LiDAR silent for 2 s; odometry goes on (the robot 5 m further).
  rig.odometry(0.0, 3.1);
  // The decoder closes the scan open at the silence with the first packet
  // after it: a slice stamped before the silence, handed over after it.
  rig.mapper.process(rig.ground_slice(last_start_s + kSlice_s, 3.0));
  // Then the scans after the silence.
  for (double t = 3.0; t < 3.5 - 1e-9; t += kSlice_s) {
    rig.odometry(0.0, t + kSlice_s + 0.02);
    rig.mapper.process(rig.ground_slice(t));
  }
  const MapperCounters& c = rig.mapper.counters();
  EXPECT_EQ(c.slices_clock_mismatch.load(), 0u);
  EXPECT_EQ(c.slices_after_odometry.load(), 0u);
  EXPECT_EQ(rig.mismatch_ns.reader.load(), 0);
  EXPECT_EQ(c.occupied_cells.load(), 0u) << "flat ground: nothing may be an obstacle";
  // The robot drove from x = 0 to 8.75 m. Before the silence the sensor saw
  // x = 3-8.4 m; after it, from x = 7.5 m on: x = 10.5-14.5 m, seen only from
  // the poses after the silence (placed at the pose before it, 5 m back, those
  // points would have fallen on ground already known).
  for (const double x : {4.0, 8.0, 11.0, 13.0, 14.0}) {
    EXPECT_EQ(rig.cell_at(x, 0.0), core::CellState::kFree) << "x = " << x;
  }
  EXPECT_EQ(rig.cell_at(17.0, 0.0), core::CellState::kUnknown) << "never seen";
}

TEST(MapperGaps, SlicesDuringAnOdometryGapAreNotAClockMismatch) {
  GapRig rig;
  for (double t = 0.0; t < 1.0 - 1e-9; t += kSlice_s) {
    rig.odometry(0.0, t + kSlice_s + 0.02);
    rig.mapper.process(rig.ground_slice(t));
  }
  const std::uint64_t updates = rig.mapper.counters().updates.load();
  // Odometry stops at 1.04 s; the LiDAR goes on for 2 s.
  for (double t = 1.0; t < 3.0 - 1e-9; t += kSlice_s) rig.mapper.process(rig.ground_slice(t));
  const MapperCounters& c = rig.mapper.counters();
  EXPECT_GT(c.slices_after_odometry.load(), 60u) << "the slices of the gap, counted";
  EXPECT_EQ(c.slices_clock_mismatch.load(), 0u);
  EXPECT_EQ(rig.mismatch_ns.reader.load(), 0) << "the control cycle must keep 'odometry stale'";
  EXPECT_LT(c.updates.load(), updates + 12) << "only those within the tolerance are mapped";
  // Odometry back: mapped again, at once.
  const std::uint64_t after = c.slices_after_odometry.load();
  rig.odometry(3.0, 3.1);
  rig.mapper.process(rig.ground_slice(3.0));
  EXPECT_EQ(c.slices_after_odometry.load(), after);
  EXPECT_EQ(c.slices_clock_mismatch.load(), 0u);
  EXPECT_EQ(rig.cell_at(kSpeed_mps * 3.0 + 4.5, 0.0), core::CellState::kFree);
}

TEST(MapperGaps, ALidarClockAheadOfFreshOdometryIsStillAClockMismatch) {
  GapRig rig;
  rig.odometry(0.0, 1.0);
  // Stamped 5 s ahead of the odometry that arrived just before it.
  SliceBuffer b = rig.ground_slice(6.0);
  b.received_ns = ns(1.01);
  rig.mapper.process(b);
  EXPECT_EQ(rig.mapper.counters().slices_clock_mismatch.load(), 1u);
  EXPECT_EQ(rig.mapper.counters().slices_after_odometry.load(), 0u);
  EXPECT_NE(rig.mismatch_ns.reader.load(), 0);
}

}  // namespace
}  // namespace ramp::app
