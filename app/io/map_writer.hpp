// Writes a map directory for people and for checks (`ramp map`), readable by
// `ramp plan` (app/io/map_reader.hpp) and ROS map_server:
//   map.pgm + map.yaml   free 254, occupied 0, unknown 205; row 0 = top (highest y)
//   elevation.npy, slope.npy, ascent_yaw.npy   float32, NaN without support; row 0 = lowest y
//   ground_mask.npy      uint8, 1 where a ground return of the scan fell
//   map.png              like the paper's Fig. 3: light grey free, dark grey unknown,
//                        obstacles magenta (low) to cyan (high), ground returns brown dots
// Configuration-time only: allocates, throws std::runtime_error.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ramp/core/terrain_map.hpp"

namespace ramp::app {

// Per cell of the TerrainMap (same order), from the scan's classified returns.
struct MapOverlay {
  std::vector<std::uint8_t> ground_mask;  // 1: a ground return fell in the cell
  std::vector<float> obstacle_height_m;   // highest obstacle return above ground; NaN: none
  double band_low_m = 0.25;               // colour scale of the obstacles
  double band_high_m = 2.0;
};

void write_map_dir(const std::string& dir, const core::TerrainMap& map, const MapOverlay& overlay);

}  // namespace ramp::app
