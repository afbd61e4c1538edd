// rough: undulating ground, seeded value noise at a few wavelengths, added to
// the profile. Each octave interpolates random lattice heights in [-1, 1]
// (quintic fade, so the surface and its slope are continuous); amplitudes go
// with the wavelength, as on natural ground, and sum to rough_amplitude_m, so
// |noise| <= rough_amplitude_m everywhere. Integer hashing and arithmetic
// only: the same seed gives the same ground on every standard library.
#pragma once

#include <array>
#include <cstdint>

#include "app/sim/world.hpp"

namespace ramp::sim {

class RoughNoise {
 public:
  static constexpr int kMaxOctaves = 8;

  RoughNoise(const TerrainParams& t, std::uint64_t seed) noexcept;
  [[nodiscard]] double operator()(double x_m, double y_m) const noexcept;

 private:
  struct Octave {
    double wavelength_m = 1.0, amplitude_m = 0.0;
    double offset_x_m = 0.0, offset_y_m = 0.0;  // so the octaves' lattices do not align
    std::uint64_t key = 0;
  };
  [[nodiscard]] static double lattice(std::uint64_t key, std::int64_t i, std::int64_t j) noexcept;

  std::array<Octave, kMaxOctaves> octaves_{};
  int count_ = 0;
};

// The noise's seed from the trial seed: its own stream, so that the rocks of
// a seed do not move when a terrain turns rough.
[[nodiscard]] std::uint64_t rough_seed(std::uint64_t trial_seed) noexcept;

}  // namespace ramp::sim
