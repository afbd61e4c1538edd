// Two optional viewing outputs handed to the telemetry thread (dds.scan_*,
// dds.rollouts_*): the latest assembled scan, decimated, from the mapper; a
// decimated set of the planner's sampled rollouts from the control cycle.
// Each mailbox slot is sized once at start-up (init with `resize`); the
// writer only fills the slot and sets `count`, so neither thread allocates.
#pragma once

#include <cstdint>
#include <vector>

#include "ramp/core/plan/planner.hpp"

namespace ramp::app {

// A scan point in the odometry frame (the sensor pose nearest the point's
// own time), the layout of the PointCloud2 rt/ramp/scan writes.
struct ScanPoint {
  float x_m = 0.0f, y_m = 0.0f, z_m = 0.0f;
  float intensity = 0.0f;
};

struct ScanSnapshot {
  std::vector<ScanPoint> points;  // capacity fixed at start-up
  std::size_t count = 0;
  std::uint64_t newest_slice = 0;  // LidarInput slice number of the scan's last slice
  double scan_start_s = 0.0;       // LiDAR clock
  bool truncated = false;          // the scan had more kept points than capacity
};

struct RolloutSnapshot {
  std::vector<core::RolloutPoint> points;  // capacity fixed at start-up
  std::size_t count = 0;                   // points; rollouts = count / points_per_rollout
  int points_per_rollout = 0;
  std::uint64_t cycle = 0;  // control cycle that planned them
  std::int64_t wake_ns = 0;
  double odom_stamp_s = 0.0;  // the pose they start from (data clock)
};

}  // namespace ramp::app
