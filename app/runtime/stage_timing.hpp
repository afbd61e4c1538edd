// Per-stage timing, described once like the counters: a latency histogram and
// the latest sample, single writer (the stage's thread), any reader. A task
// lists its stages in visit_timings():
//   v.timing(name, const rt::LatencyHistogram&, last_ns (-1: not kept), meaning)
// and the status line, the final report and the DDS status walk that list
// (stack_report.hpp); nothing names a stage by hand.
#pragma once

#include <atomic>
#include <cstdint>

#include "ramp/rt/latency_histogram.hpp"

namespace ramp::app {

struct StageTiming {
  rt::LatencyHistogram ns;
  std::atomic<std::int64_t> last_ns{-1};  // -1: never

  // Writer thread only. Real-time safe.
  void record(std::int64_t d_ns) noexcept {
    ns.record(d_ns);
    last_ns.store(d_ns, std::memory_order_relaxed);
  }
};

}  // namespace ramp::app
