// Per-stage timing, described once like the counters: a latency histogram and
// the latest sample, single writer (the stage's thread), any reader. A task
// lists its stages in visit_timings():
//   v.timing(name, const rt::LatencyHistogram&, last_ns (-1: not kept), meaning)
// and the status line, the final report and the DDS status walk that list
// (app/runtime/stack_report.cc); nothing names a stage by hand.
//
// A stage is timed by scope: a ScopedStageTimer starts at construction and
// records the elapsed CLOCK_MONOTONIC nanoseconds when it goes out of scope
// (or at stop(), whose end time the caller may use). noexcept, no allocation.
#pragma once

#include <atomic>
#include <cstdint>

#include "ramp/rt/latency_histogram.hpp"
#include "ramp/rt/monotonic_clock.hpp"

namespace ramp::rt {

struct StageTiming {
  LatencyHistogram ns;
  std::atomic<std::int64_t> last_ns{-1};  // -1: never

  // Writer thread only. Real-time safe.
  void record(std::int64_t d_ns) noexcept {
    ns.record(d_ns);
    last_ns.store(d_ns, std::memory_order_relaxed);
  }
  [[nodiscard]] std::int64_t last() const noexcept {
    return last_ns.load(std::memory_order_relaxed);
  }
};

class ScopedStageTimer {
 public:
  explicit ScopedStageTimer(StageTiming& timing) noexcept
      : timing_(&timing), start_ns_(monotonic_now_ns()) {}
  ~ScopedStageTimer() { (void)stop(); }
  ScopedStageTimer(const ScopedStageTimer&) = delete;
  ScopedStageTimer& operator=(const ScopedStageTimer&) = delete;

  [[nodiscard]] std::int64_t start_ns() const noexcept { return start_ns_; }
  // Ends the stage now and records it (once: later calls and the destructor
  // record nothing). Returns the end time, or the first end after the first call.
  std::int64_t stop() noexcept {
    if (timing_ != nullptr) {
      end_ns_ = monotonic_now_ns();
      timing_->record(end_ns_ - start_ns_);
      timing_ = nullptr;
    }
    return end_ns_;
  }

 private:
  StageTiming* timing_;
  std::int64_t start_ns_;
  std::int64_t end_ns_ = 0;
};

}  // namespace ramp::rt
