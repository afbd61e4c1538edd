#include "app/sim/stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app/sim/world.hpp"

namespace ramp::sim {

std::pair<double, double> wilson_95(int k, int n) noexcept {
  if (n <= 0) return {0.0, 1.0};
  constexpr double z = 1.96;
  const double p = static_cast<double>(k) / n, z2n = z * z / n;
  const double centre = (p + z2n / 2) / (1 + z2n);
  const double half = z * std::sqrt(p * (1 - p) / n + z2n / (4.0 * n)) / (1 + z2n);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

std::string percent_wilson_95(int k, int n) {
  const auto [lo, hi] = wilson_95(k, n);
  char b[96];
  std::snprintf(b, sizeof b, "%.0f%% [%.0f, %.0f]", n ? 100.0 * k / n : 0.0, 100 * lo, 100 * hi);
  return b;
}

std::pair<double, double> bootstrap_mean_95(const std::vector<double>& x, std::uint64_t seed,
                                            int resamples) {
  if (x.empty()) return {NAN, NAN};
  SplitMix64 rng(seed);
  std::vector<double> means(static_cast<std::size_t>(resamples));
  for (auto& m : means) {
    double sum = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) sum += x[rng.next() % x.size()];
    m = sum / static_cast<double>(x.size());
  }
  std::sort(means.begin(), means.end());
  const auto at = [&](double q) {
    return means[static_cast<std::size_t>(q * static_cast<double>(resamples - 1))];
  };
  return {at(0.025), at(0.975)};
}

}  // namespace ramp::sim
