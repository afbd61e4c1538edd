// Point clouds from files for offline tools (`ramp map`): KITTI .bin
// (little-endian float32 x, y, z, intensity) and PCD v0.7 (DATA ascii or
// binary; fields x y z and optionally intensity, float32 or float64), plus
// SemanticKITTI-format .label files (uint32 a point). Points keep file order
// (no-returns included) so labels line up. Configuration-time only: allocates, throws.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ramp/core/types.hpp"

namespace ramp::app {

// By extension: ".pcd" is PCD, anything else the KITTI layout. Throws
// std::runtime_error naming the file and the problem.
std::vector<core::LidarPoint> read_cloud(const std::string& path);
std::vector<core::LidarPoint> read_kitti_bin(const std::string& path);
std::vector<core::LidarPoint> read_pcd(const std::string& path);
std::vector<std::uint32_t> read_labels(const std::string& path);

}  // namespace ramp::app
