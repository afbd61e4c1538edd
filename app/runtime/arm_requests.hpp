// Re-arm requests after a latched wheel fault, from any thread: the DDS
// input's ramp/arm and the main thread's SIGUSR1. A count the control cycle
// compares with the last one it acted on; fetch_add, so none is lost with
// two writers. Lock-free, noexcept: real-time safe on both sides.
#pragma once

#include <atomic>
#include <cstdint>

namespace ramp::app {

class ArmRequests {
 public:
  void request() noexcept { count_.fetch_add(1, std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t count() const noexcept {
    return count_.load(std::memory_order_relaxed);
  }

 private:
  std::atomic<std::uint64_t> count_{0};
};

}  // namespace ramp::app
