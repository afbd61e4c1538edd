#include "app/sim/terrain_rough.hpp"

#include <algorithm>
#include <cmath>

namespace ramp::sim {
namespace {

double fade(double u) noexcept { return u * u * u * (u * (u * 6.0 - 15.0) + 10.0); }

}  // namespace

std::uint64_t rough_seed(std::uint64_t trial_seed) noexcept {
  constexpr std::uint64_t kStream = 0x726f756768ull;  // "rough"
  return SplitMix64(trial_seed ^ kStream).next();
}

RoughNoise::RoughNoise(const TerrainParams& t, std::uint64_t seed) noexcept {
  count_ = std::clamp(t.rough_octaves, 1, kMaxOctaves);
  SplitMix64 rng(seed);
  double total = 0.0;
  for (int k = 0; k < count_; ++k) {
    Octave& o = octaves_[static_cast<std::size_t>(k)];
    const double f = count_ > 1 ? static_cast<double>(k) / (count_ - 1) : 0.0;
    o.wavelength_m =
        t.rough_wavelength_max_m * std::pow(t.rough_wavelength_min_m / t.rough_wavelength_max_m, f);
    o.amplitude_m = o.wavelength_m;
    total += o.amplitude_m;
    o.offset_x_m = rng.uniform(0.0, o.wavelength_m);
    o.offset_y_m = rng.uniform(0.0, o.wavelength_m);
    o.key = rng.next();
  }
  for (int k = 0; k < count_; ++k) {
    octaves_[static_cast<std::size_t>(k)].amplitude_m *= t.rough_amplitude_m / total;
  }
}

double RoughNoise::lattice(std::uint64_t key, std::int64_t i, std::int64_t j) noexcept {
  const auto ui = static_cast<std::uint64_t>(i), uj = static_cast<std::uint64_t>(j);
  SplitMix64 h(key ^ (ui * 0x9E3779B97F4A7C15ull) ^ (uj * 0xC2B2AE3D27D4EB4Full));
  return h.uniform(-1.0, 1.0);
}

double RoughNoise::operator()(double x_m, double y_m) const noexcept {
  double z = 0.0;
  for (int k = 0; k < count_; ++k) {
    const Octave& o = octaves_[static_cast<std::size_t>(k)];
    const double u = (x_m + o.offset_x_m) / o.wavelength_m;
    const double v = (y_m + o.offset_y_m) / o.wavelength_m;
    const double fu = std::floor(u), fv = std::floor(v);
    const auto i = static_cast<std::int64_t>(fu), j = static_cast<std::int64_t>(fv);
    const double a = fade(u - fu), b = fade(v - fv);
    const double z0 = lattice(o.key, i, j) + a * (lattice(o.key, i + 1, j) - lattice(o.key, i, j));
    const double z1 =
        lattice(o.key, i, j + 1) + a * (lattice(o.key, i + 1, j + 1) - lattice(o.key, i, j + 1));
    z += o.amplitude_m * (z0 + b * (z1 - z0));
  }
  return z;
}

}  // namespace ramp::sim
