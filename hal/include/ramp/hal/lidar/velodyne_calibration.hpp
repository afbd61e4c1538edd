// Per-laser calibration of a Velodyne sensor, as the ROS drivers publish it
// (ros-drivers/velodyne and nebula YAML: lasers: [{laser_id, rot_correction,
// vert_correction, dist_correction, vert_offset_correction,
// horiz_offset_correction, ...}], angles in rad, distances in m).
// Configuration time only: loading throws std::runtime_error with the reason,
// naming the file, the line and the key ("cal.yaml: line 4, column 3:
// lasers[2].vert_correction: found 'x', allowed: ...").
#pragma once

#include <string>
#include <vector>

#include "ramp/hal/lidar/lidar_params.hpp"

namespace ramp::hal {

struct LaserCalibration {
  double rot_correction_rad = 0.0;   // subtracted from the firing azimuth
  double vert_correction_rad = 0.0;  // elevation
  double dist_correction_m = 0.0;
  double vert_offset_m = 0.0;
  double horiz_offset_m = 0.0;
  int ring = 0;  // 0 = lowest beam (filled by finalize())
};

struct VelodyneCalibration {
  std::vector<LaserCalibration> lasers;  // index = laser_id (channel in the block)
  // Sorts the beams by elevation to number the rings; throws on an empty table.
  void finalize();
};

// The manufacturer's nominal table for the model (no per-unit corrections).
VelodyneCalibration builtin_calibration(LidarModel model);
// Reads a calibration YAML (block or flow style, through yaml-cpp). Throws on
// I/O or format errors; `source` names the text in them.
VelodyneCalibration load_velodyne_calibration(const std::string& path);
VelodyneCalibration parse_velodyne_calibration(const std::string& text,
                                               const std::string& source = "calibration");
// Lasers per model (16 or 32); throws for Ouster.
int velodyne_laser_count(LidarModel model);

}  // namespace ramp::hal
