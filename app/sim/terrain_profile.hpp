// The profile terrain (flat run-up, a straight slope, a plateau, flat ground
// beyond, all along x) and the grid that every generated terrain is sampled
// on. The other generators (terrain_shapes, terrain_rough, terrain_scan) add
// their relief to this profile, so each kind may keep a hill.
#pragma once

#include <cstddef>

#include "app/sim/world.hpp"

namespace ramp::sim {

inline constexpr double kMarginBehindStart_m = 10.0;
// At most this many height samples (32 MiB of floats; MuJoCo and the ray
// caster hold copies): 500 x 500 m at 0.17 m. cross_check() enforces it.
inline constexpr std::size_t kMaxTerrainSamples = std::size_t{1} << 23;

// The grid of a generated terrain, heights zero: x from -kMarginBehindStart_m
// to terrain_end_x_m(t), y across width_m centred on 0. Throws
// std::runtime_error beyond kMaxTerrainSamples (a scenario built in code).
[[nodiscard]] Heightfield terrain_grid(const TerrainParams& t);
// Samples in that grid, in double: a fuzzed extent must not overflow an int
// before cross_check() rejects it.
[[nodiscard]] double terrain_grid_samples(const TerrainParams& t) noexcept;

// f averaged over a window of length_m centred on x_m: rounds the kinks of a
// piecewise-linear shape (a real foot, crest or ditch rim has none, and a
// kink would high-centre the chassis).
template <class F>
[[nodiscard]] double box_filtered(const F& f, double x_m, double length_m) {
  if (length_m <= 0.0) return f(x_m);
  constexpr int kSamples = 32;
  double sum = 0.0;
  for (int i = 0; i < kSamples; ++i) sum += f(x_m + length_m * ((i + 0.5) / kSamples - 0.5));
  return sum / kSamples;
}

// Height of the profile at x (0 on the run-up, hill_height_m on the plateau).
[[nodiscard]] double profile_m(const TerrainParams& t, double x_m);
// The profile sampled on terrain_grid(t) (the "profile" kind).
[[nodiscard]] Heightfield profile_field(const TerrainParams& t);

}  // namespace ramp::sim
