// rt::Counter (one writer, any readers) and the counter schema walkers.
#include <gtest/gtest.h>

#include <atomic>
#include <string>
#include <thread>
#include <vector>

#include "ramp/rt/counter.hpp"
#include "ramp/rt/counter_schema.hpp"

namespace ramp::rt {
namespace {

struct Inner {
  Counter retries;
  template <class V>
  void visit(V& v) const {
    v.counter("retries", retries, "attempts", "link retries");
  }
};

struct Outer {
  Counter frames;
  Counter dropped;
  Inner link;
  template <class V>
  void visit(V& v) const {
    v.counter("frames", frames, "frames", "frames received");
    v.counter("dropped", dropped, "frames", "frames dropped");
    v.section("link", link);
  }
};

TEST(Counter, WriterAndReaderThreads) {
  // One writer increments, a reader polls concurrently: the reader never sees
  // a value go backwards, and the last value is exact (run under TSan).
  constexpr std::uint64_t kN = 200000;
  Outer c;
  std::atomic<bool> done{false}, reading{false};
  std::thread writer([&] {
    while (!reading.load(std::memory_order_acquire)) std::this_thread::yield();
    for (std::uint64_t i = 0; i < kN; ++i) {
      ++c.frames;
      if (i % 3 == 0) c.link.retries += 2;
    }
    done.store(true, std::memory_order_release);
  });
  std::uint64_t last = 0, last_sum = 0, reads = 0;
  bool monotonic = true;
  reading.store(true, std::memory_order_release);
  do {
    const std::uint64_t v = c.frames.load();
    monotonic &= v >= last;
    last = v;
    std::uint64_t sum = 0;
    for_each_counter(c, [&](const CounterInfo& i) { sum += i.value; });  // the walker, concurrently
    monotonic &= sum >= last_sum;
    last_sum = sum;
    ++reads;
  } while (!done.load(std::memory_order_acquire));
  writer.join();
  EXPECT_TRUE(monotonic);
  EXPECT_GT(reads, 0u);
  EXPECT_EQ(c.frames.load(), kN);
  EXPECT_EQ(c.link.retries.load(), 2 * ((kN + 2) / 3));
}

TEST(Counter, CopyIsASnapshotAndReadsLikeAnInteger) {
  Counter a;
  a.add(5);
  a++;
  const Counter b = a;
  a.inc();
  EXPECT_EQ(b, 6u);
  EXPECT_EQ(a.load(), 7u);
  a.set(3);  // gauges
  EXPECT_EQ(static_cast<unsigned long long>(a), 3ull);
}

TEST(CounterSchema, WalksNamesUnitsAndSections) {
  Outer c;
  c.frames.add(12);
  c.link.retries.inc();
  std::vector<std::string> seen;
  for_each_counter(
      c,
      [&](const CounterInfo& i) {
        seen.push_back(std::string(i.name) + "=" + std::to_string(i.value) + " " + i.unit + " (" +
                       i.meaning + ")");
      },
      "can");
  ASSERT_EQ(seen.size(), 3u);
  EXPECT_EQ(seen[0], "can.frames=12 frames (frames received)");
  EXPECT_EQ(seen[1], "can.dropped=0 frames (frames dropped)");
  EXPECT_EQ(seen[2], "can.link.retries=1 attempts (link retries)");
}

TEST(CounterSchema, FormatsStatusLinesAndReports) {
  Outer c;
  c.frames.add(12);
  c.link.retries.inc();
  char line[128];
  const std::size_t n =
      format_counters(c, line, sizeof line, {.prefix = "can", .separator = ' ', .skip_zero = true});
  EXPECT_STREQ(line, "can.frames=12 can.link.retries=1");
  EXPECT_EQ(n, std::string(line).size());
  EXPECT_EQ(counters_to_string(c, {.with_unit = true}),
            "frames=12 frames\ndropped=0 frames\nlink.retries=1 attempts");
  // Too small a buffer: cut at an entry boundary, NUL-terminated, the needed
  // length returned.
  char tiny[16];
  const std::size_t need = format_counters(c, tiny, sizeof tiny, {.separator = ' '});
  EXPECT_STREQ(tiny, "frames=12");
  EXPECT_GE(need, sizeof tiny);
  EXPECT_EQ(need, std::string("frames=12 dropped=0 link.retries=1").size());
}

}  // namespace
}  // namespace ramp::rt
