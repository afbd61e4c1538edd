// The planner's view of the world: a dense, axis-aligned snapshot of the
// rolling map, in the odom frame. The mapping side exports it (a copy, so it
// can travel through a mailbox); the planner reads nothing else.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

namespace ramp::core {

enum class CellState : std::uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };

struct TerrainMap {
  double origin_x_m = 0.0;  // odom x of the lower-left corner of cell (0, 0)
  double origin_y_m = 0.0;
  double resolution_m = 0.2;
  int width = 0;   // cells along x
  int height = 0;  // cells along y; row 0 is the lowest y
  // Row-major, index = row * width + col. Sized width * height.
  std::vector<CellState> state;
  // NaN where there is no ground support. Radians.
  std::vector<float> slope_rad;       // xi = acos(n_z)
  std::vector<float> ascent_yaw_rad;  // Yaw(grad psi), steepest ascent, odom frame
  std::vector<float> elevation_m;
  // 1: unknown and in the sensor's shadow at the last update (map shadow_range_m),
  // where an obstacle could stand unseen; 0 elsewhere, and everywhere when off.
  std::vector<std::uint8_t> hidden;

  void resize(int w, int h) {
    width = w;
    height = h;
    const auto n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
    state.assign(n, CellState::kUnknown);
    slope_rad.assign(n, NAN);
    ascent_yaw_rad.assign(n, NAN);
    elevation_m.assign(n, NAN);
    hidden.assign(n, 0);
  }
  [[nodiscard]] bool contains(int col, int row) const noexcept {
    return col >= 0 && row >= 0 && col < width && row < height;
  }
  [[nodiscard]] std::size_t index(int col, int row) const noexcept {
    return static_cast<std::size_t>(row) * static_cast<std::size_t>(width) +
           static_cast<std::size_t>(col);
  }
};

}  // namespace ramp::core
