// Confidence intervals for the summary table. Pure functions.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace ramp::sim {

// Wilson score interval of k successes in n trials, 95% (z = 1.96).
std::pair<double, double> wilson_95(int k, int n) noexcept;
// "64% [50, 76]": k of n with its Wilson interval, as summary.md prints rates.
std::string percent_wilson_95(int k, int n);
// Percentile bootstrap 95% interval of the mean (seeded, deterministic).
std::pair<double, double> bootstrap_mean_95(const std::vector<double>& x, std::uint64_t seed,
                                            int resamples = 2000);

}  // namespace ramp::sim
