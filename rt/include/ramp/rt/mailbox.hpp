// Latest-value mailbox for large snapshots (maps, plans): a triple buffer.
//
// One writer thread, one reader thread, both wait-free, no allocation after
// construction. The writer fills its private back buffer in place (no copy of
// the snapshot through the mailbox) and publishes it with one atomic
// exchange; the reader takes the newest published buffer with another. A
// value the reader never took is simply overwritten (latest wins), which is
// what state wants: the planner needs the newest map, not every map.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>

namespace ramp::rt {

template <class T>
class Mailbox {
 public:
  // Configuration time: T's default constructor may allocate (size buffers
  // through init() before threads start).
  Mailbox() = default;
  Mailbox(const Mailbox&) = delete;
  Mailbox& operator=(const Mailbox&) = delete;

  // Before any thread uses the mailbox: shape all three buffers alike, e.g.
  // to preallocate a map's arrays. f(T&) is called once per buffer.
  template <class F>
  void init(F&& f) {
    for (auto& b : buffers_) f(b);
  }

  // Writer only: the buffer to fill. Stays the writer's until publish().
  [[nodiscard]] T& back() noexcept { return buffers_[back_]; }

  // Writer only: makes back() the newest value and hands the writer a free buffer.
  void publish() noexcept {
    const std::uint32_t old = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel);
    back_ = old & kIndexMask;
    published_.fetch_add(1, std::memory_order_relaxed);
  }

  // Reader only: if a new value was published since the last call, makes it
  // the reader's and returns true. The value is then at front().
  [[nodiscard]] bool try_take() noexcept {
    if ((middle_.load(std::memory_order_relaxed) & kFresh) == 0) return false;
    const std::uint32_t old = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = old & kIndexMask;
    return true;
  }
  // Reader only: the value taken last (default-constructed before the first).
  [[nodiscard]] const T& front() const noexcept { return buffers_[front_]; }

  // Either side: how many values were published in total.
  [[nodiscard]] std::uint64_t published() const noexcept {
    return published_.load(std::memory_order_relaxed);
  }

 private:
  static constexpr std::uint32_t kFresh = 0x4;
  static constexpr std::uint32_t kIndexMask = 0x3;

  std::array<T, 3> buffers_{};
  std::uint32_t back_ = 0;                  // writer's buffer
  std::atomic<std::uint32_t> middle_{1};    // shared: index | kFresh
  std::uint32_t front_ = 2;                 // reader's buffer
  std::atomic<std::uint64_t> published_{0};
  static_assert(std::atomic<std::uint32_t>::is_always_lock_free);
};

}  // namespace ramp::rt
