#include "app/sim/terrain_profile.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ramp::sim {

double terrain_grid_samples(const TerrainParams& t) noexcept {
  const double length = kMarginBehindStart_m + hill_end_x_m(t) + t.beyond_m;
  return (std::ceil(length / t.resolution_m) + 1) * (std::ceil(t.width_m / t.resolution_m) + 1);
}

Heightfield terrain_grid(const TerrainParams& t) {
  if (terrain_grid_samples(t) > static_cast<double>(kMaxTerrainSamples)) {
    throw std::runtime_error("terrain: a grid of " + std::to_string(terrain_grid_samples(t)) +
                             " samples, allowed: at most " + std::to_string(kMaxTerrainSamples));
  }
  Heightfield h;
  h.resolution_m = t.resolution_m;
  h.x0_m = -kMarginBehindStart_m;
  h.y0_m = -t.width_m / 2;
  const double length = kMarginBehindStart_m + hill_end_x_m(t) + t.beyond_m;
  h.cols = static_cast<int>(std::ceil(length / t.resolution_m)) + 1;
  h.rows = static_cast<int>(std::ceil(t.width_m / t.resolution_m)) + 1;
  h.z_m.assign(static_cast<std::size_t>(h.cols) * static_cast<std::size_t>(h.rows), 0.0f);
  return h;
}

double profile_m(const TerrainParams& t, double x_m) {
  const double grade = slope_length_m(t) > 0.0 ? t.hill_height_m / slope_length_m(t) : 0.0;
  const auto linear = [&](double x) {
    return std::clamp((x - t.runup_m) * grade, 0.0, t.hill_height_m);
  };
  return box_filtered(linear, x_m, t.edge_round_m);
}

Heightfield profile_field(const TerrainParams& t) {
  Heightfield h = terrain_grid(t);
  for (int c = 0; c < h.cols; ++c) {
    const auto z = static_cast<float>(profile_m(t, h.x0_m + c * t.resolution_m));
    for (int r = 0; r < h.rows; ++r) h.z_m[static_cast<std::size_t>(r) * h.cols + c] = z;
  }
  return h;
}

}  // namespace ramp::sim
