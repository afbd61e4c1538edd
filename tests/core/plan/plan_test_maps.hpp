// Constructed maps and helpers for the planner tests.
#pragma once

#include <cmath>
#include <functional>

#include "ramp/core/plan/planner.hpp"
#include "ramp/core/terrain_map.hpp"

namespace ramp::core::test {

inline constexpr double kDeg = 3.14159265358979323846 / 180.0;

// width x height cells at `res`, origin (0, 0), every cell `fill`, flat.
inline TerrainMap flat_map(int width, int height, double res, CellState fill) {
  TerrainMap m;
  m.resolution_m = res;
  m.resize(width, height);
  for (auto& s : m.state) s = fill;
  for (auto& s : m.slope_rad) s = 0.0f;
  for (auto& s : m.ascent_yaw_rad) s = 0.0f;
  return m;
}

// Sets every cell whose centre satisfies pred(x, y).
inline void paint(TerrainMap& m, const std::function<bool(double, double)>& pred, CellState state) {
  for (int r = 0; r < m.height; ++r) {
    for (int c = 0; c < m.width; ++c) {
      const double x = m.origin_x_m + (c + 0.5) * m.resolution_m;
      const double y = m.origin_y_m + (r + 0.5) * m.resolution_m;
      if (pred(x, y)) m.state[m.index(c, r)] = state;
    }
  }
}

inline void paint_slope(TerrainMap& m, const std::function<bool(double, double)>& pred,
                        double slope_rad, double ascent_yaw_rad) {
  for (int r = 0; r < m.height; ++r) {
    for (int c = 0; c < m.width; ++c) {
      const double x = m.origin_x_m + (c + 0.5) * m.resolution_m;
      const double y = m.origin_y_m + (r + 0.5) * m.resolution_m;
      if (pred(x, y)) {
        m.slope_rad[m.index(c, r)] = static_cast<float>(slope_rad);
        m.ascent_yaw_rad[m.index(c, r)] = static_cast<float>(ascent_yaw_rad);
      }
    }
  }
}

// 50 m x 50 m at 0.2 m: unknown beyond x = 30 m, a rock of 2 m radius at
// (20, 27), a 20 deg slope (ascent yaw 0.3) beyond x = 15 m.
inline TerrainMap slope_rock_map() {
  TerrainMap map = flat_map(250, 250, 0.2, CellState::kFree);
  paint(
      map, [](double x, double) { return x > 30.0; }, CellState::kUnknown);
  paint(
      map, [](double x, double y) { return std::hypot(x - 20.0, y - 27.0) < 2.0; },
      CellState::kOccupied);
  paint_slope(
      map, [](double x, double) { return x > 15.0; }, 20.0 * kDeg, 0.3);
  return map;
}

// Small, fast settings for unit tests (ASan, qemu): K and horizon kept low.
inline PlannerParams test_params(int samples = 512, int iterations = 1) {
  PlannerParams p;
  p.samples = samples;
  p.iterations = iterations;
  p.threads = 2;
  return p;
}

}  // namespace ramp::core::test
