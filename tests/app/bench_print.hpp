// One latency histogram as a line of a bench's figures (p50, p99, max in ms).
#pragma once

#include <cstdio>

#include "ramp/rt/latency_histogram.hpp"

namespace ramp::bench {

inline double ms(std::uint64_t ns) { return static_cast<double>(ns) * 1e-6; }

inline void print_hist(const char* name, const rt::LatencyHistogram& h) {
  std::printf("%-34s n %8llu  p50 %8.3f  p99 %8.3f  max %8.3f ms\n", name,
              static_cast<unsigned long long>(h.count()), ms(h.percentile_ns(0.5)),
              ms(h.percentile_ns(0.99)), ms(h.max_ns()));
}

}  // namespace ramp::bench
