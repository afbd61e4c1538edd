// scan: ground from a real LiDAR scan. The points of a KITTI-layout frame
// (.bin: float32 x, y, z, intensity; .label: uint32 a point, label & 0xFFFF
// the class) whose class is ground are rasterised to the terrain grid,
// the sensor at (scan_x_m, 0) with its x forward along world x: the median z
// of each cell, holes filled from their filled neighbours, smoothed over
// scan_smooth_m, shifted so the ground is at z = 0 under the world origin
// (the start of the run-up). Added to the profile. Configuration time only.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "app/sim/world.hpp"

namespace ramp::sim {

// "1 3 10" or "1, 3, 10": class ids in [0, 65535]. False (out untouched
// beyond the point reached) when the text is not such a list or is empty.
[[nodiscard]] bool parse_ground_classes(const std::string& text, std::vector<std::uint32_t>& out);

struct ScanPoint {
  float x_m, y_m, z_m;  // world frame
};

// The ground points of the scan, in the world frame: (0, 0, 0) no-returns,
// non-finite points and points beyond scan_max_range_m dropped. Throws
// std::runtime_error naming the file for an unreadable or inconsistent pair.
[[nodiscard]] std::vector<ScanPoint> read_scan_ground(const TerrainParams& t,
                                                      const std::string& bin_path,
                                                      const std::string& label_path);

// The points rasterised onto grid (its heights replaced); throws when no
// point falls on the grid.
void rasterise_scan(const TerrainParams& t, const std::vector<ScanPoint>& points,
                    Heightfield& grid);

}  // namespace ramp::sim
