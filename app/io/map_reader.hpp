// Reads a map directory for offline tools (`ramp plan`): map.yaml + the image
// it names, in the ROS map_server format (free 254, occupied 0, unknown 205;
// other grey levels by the yaml thresholds), plus optional float32 layers
// slope.npy (rad), elevation.npy (m) and ascent_yaw.npy (rad).
// Orientation: the image's row 0 is the TOP row (highest y); the .npy row 0
// is the LOWEST y, like TerrainMap. Configuration-time only: allocates, throws.
#pragma once

#include <string>

#include "ramp/core/terrain_map.hpp"

namespace ramp::app {

struct MapDirInfo {
  bool has_slope = false;
  bool has_elevation = false;
  bool has_ascent_yaw = false;  // read, or derived from the elevation gradient
};

// Throws std::runtime_error naming the file and the problem.
core::TerrainMap read_map_dir(const std::string& dir, MapDirInfo* info = nullptr);

}  // namespace ramp::app
