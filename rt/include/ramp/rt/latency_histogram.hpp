// Lock-free log-linear histogram of durations in nanoseconds.
//
// One thread records (the cyclic thread, every cycle: wait-free, no
// allocation); any thread may read a snapshot concurrently (counters are
// relaxed atomics, so a snapshot may be a few samples behind but every count
// is whole). Buckets are 8 per power of two: <= 12.5% relative error, from
// 1 ns to ~2^63 ns, in 4 KiB.
#pragma once

#include <array>
#include <atomic>
#include <bit>
#include <cstdint>

namespace ramp::rt {

class LatencyHistogram {
 public:
  static constexpr int kSubBits = 3;
  static constexpr int kSub = 1 << kSubBits;
  static constexpr int kBuckets = (64 - kSubBits + 1) * kSub;

  // Recording thread only. Negative durations count as 0.
  void record(std::int64_t ns) noexcept {
    const std::uint64_t v = ns < 0 ? 0 : static_cast<std::uint64_t>(ns);
    bump(counts_[bucket_of(v)]);
    bump(count_);
    store(sum_ns_, sum_ns_.load(std::memory_order_relaxed) + v);
    if (v > max_ns_.load(std::memory_order_relaxed)) store(max_ns_, v);
    if (v < min_ns_.load(std::memory_order_relaxed)) store(min_ns_, v);
  }

  // Any thread.
  [[nodiscard]] std::uint64_t count() const noexcept { return count_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t max_ns() const noexcept { return max_ns_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t min_ns() const noexcept {
    return count() == 0 ? 0 : min_ns_.load(std::memory_order_relaxed);
  }
  [[nodiscard]] double mean_ns() const noexcept {
    const auto n = count();
    return n == 0 ? 0.0 : static_cast<double>(sum_ns_.load(std::memory_order_relaxed)) / n;
  }
  // The value below which a fraction q (0..1) of the samples lie, as the
  // midpoint of its bucket (exact below 8 ns). 0 when empty.
  [[nodiscard]] std::uint64_t percentile_ns(double q) const noexcept {
    std::array<std::uint64_t, kBuckets> snap;
    std::uint64_t total = 0;
    for (int i = 0; i < kBuckets; ++i) {
      snap[i] = counts_[i].load(std::memory_order_relaxed);
      total += snap[i];
    }
    if (total == 0) return 0;
    const double target = q <= 0.0 ? 1.0 : q >= 1.0 ? static_cast<double>(total) : q * total;
    std::uint64_t seen = 0;
    for (int i = 0; i < kBuckets; ++i) {
      seen += snap[i];
      if (static_cast<double>(seen) >= target) {
        // The bucket midpoint, kept within the observed extremes.
        const std::uint64_t mid = (lower_bound(i) + upper_bound(i)) / 2;
        const std::uint64_t hi = max_ns(), lo = min_ns();
        return mid > hi ? hi : mid < lo ? lo : mid;
      }
    }
    return max_ns();
  }

  static constexpr int bucket_of(std::uint64_t v) noexcept {
    if (v < kSub) return static_cast<int>(v);
    const int e = 63 - std::countl_zero(v);  // >= kSubBits
    const int sub = static_cast<int>((v >> (e - kSubBits)) & (kSub - 1));
    return (e - kSubBits + 1) * kSub + sub;
  }
  static constexpr std::uint64_t lower_bound(int bucket) noexcept {
    if (bucket < kSub) return static_cast<std::uint64_t>(bucket);
    const int e = bucket / kSub + kSubBits - 1;
    const std::uint64_t sub = static_cast<std::uint64_t>(bucket % kSub);
    return (std::uint64_t{1} << e) | (sub << (e - kSubBits));
  }
  static constexpr std::uint64_t upper_bound(int bucket) noexcept {
    if (bucket < kSub) return static_cast<std::uint64_t>(bucket);
    const int e = bucket / kSub + kSubBits - 1;
    return lower_bound(bucket) + (std::uint64_t{1} << (e - kSubBits)) - 1;
  }

 private:
  // Single writer: a relaxed load + store is enough and cheaper than an RMW.
  static void bump(std::atomic<std::uint64_t>& a) noexcept {
    a.store(a.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  }
  static void store(std::atomic<std::uint64_t>& a, std::uint64_t v) noexcept {
    a.store(v, std::memory_order_relaxed);
  }

  std::array<std::atomic<std::uint64_t>, kBuckets> counts_{};
  std::atomic<std::uint64_t> count_{0};
  std::atomic<std::uint64_t> sum_ns_{0};
  std::atomic<std::uint64_t> max_ns_{0};
  std::atomic<std::uint64_t> min_ns_{~std::uint64_t{0}};
};

}  // namespace ramp::rt
