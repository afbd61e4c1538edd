#include "ramp/rt/latency_histogram.hpp"

#include <gtest/gtest.h>

#include <thread>

namespace ramp::rt {
namespace {

TEST(LatencyHistogram, BucketsCoverEveryValue) {
  for (std::uint64_t v : {0ull, 1ull, 7ull, 8ull, 9ull, 15ull, 16ull, 1000ull, 123456789ull,
                          ~0ull}) {
    const int b = LatencyHistogram::bucket_of(v);
    ASSERT_GE(b, 0);
    ASSERT_LT(b, LatencyHistogram::kBuckets);
    EXPECT_LE(LatencyHistogram::lower_bound(b), v) << v;
    EXPECT_GE(LatencyHistogram::upper_bound(b), v) << v;
  }
  // Relative width <= 1/8 above the linear range.
  for (int b = LatencyHistogram::kSub; b < LatencyHistogram::kBuckets - 1; ++b) {
    const double lo = static_cast<double>(LatencyHistogram::lower_bound(b));
    const double hi = static_cast<double>(LatencyHistogram::upper_bound(b));
    EXPECT_LE((hi - lo) / lo, 0.125 + 1e-12);
    EXPECT_EQ(LatencyHistogram::upper_bound(b) + 1, LatencyHistogram::lower_bound(b + 1));
  }
}

TEST(LatencyHistogram, PercentilesAndMoments) {
  LatencyHistogram h;
  EXPECT_EQ(h.percentile_ns(0.5), 0u);
  for (int i = 1; i <= 1000; ++i) h.record(i * 1000);  // 1 us .. 1 ms
  EXPECT_EQ(h.count(), 1000u);
  EXPECT_EQ(h.min_ns(), 1000u);
  EXPECT_EQ(h.max_ns(), 1'000'000u);
  EXPECT_NEAR(h.mean_ns(), 500'500.0, 1e-6);
  EXPECT_NEAR(static_cast<double>(h.percentile_ns(0.5)), 500'000.0, 500'000.0 * 0.125);
  EXPECT_NEAR(static_cast<double>(h.percentile_ns(0.99)), 990'000.0, 990'000.0 * 0.125);
  h.record(-5);
  EXPECT_EQ(h.min_ns(), 0u) << "negative durations count as zero";
}

TEST(LatencyHistogram, ConcurrentReaderSeesWholeCounts) {
  LatencyHistogram h;
  constexpr int kRecords = 100'000;
  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (int i = 0; i < kRecords; ++i) h.record(i % 5000);
    done.store(true, std::memory_order_release);
  });
  std::uint64_t last = 0;
  while (!done.load(std::memory_order_acquire)) {
    const auto n = h.count();
    ASSERT_GE(n, last);
    (void)h.percentile_ns(0.99);
    last = n;
  }
  writer.join();
  EXPECT_EQ(h.count(), static_cast<std::uint64_t>(kRecords));
}

}  // namespace
}  // namespace ramp::rt
