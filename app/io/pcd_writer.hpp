// Binary PCD (v0.7) writer for LiDAR scans, fields x y z intensity ring time
// as velodyne_pointcloud's XYZIRT (float32 x4, uint16 ring, float32 time).
// Not real-time: file I/O; call off the LiDAR thread or from tools.
#pragma once

#include <string>

#include "ramp/core/types.hpp"

namespace ramp::app {

// Writes the slice's points; throws std::runtime_error on I/O failure.
void write_pcd_xyzirt(const std::string& path, const core::ScanSlice& scan);

}  // namespace ramp::app
