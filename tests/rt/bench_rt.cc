// rt benchmarks: hand-off cost of the ring and the mailbox, and the wake-up
// latency of the cyclic thread over 10 s at 20 Hz and 1 kHz.
//   build/bin/bench_rt                       (all, ~25 s)
//   build/bin/bench_rt --benchmark_filter=Ring
#include <benchmark/benchmark.h>

#include <atomic>
#include <thread>

#include "ramp/rt/cyclic_thread.hpp"
#include "ramp/rt/mailbox.hpp"
#include "ramp/rt/monotonic_clock.hpp"
#include "ramp/rt/spsc_ring.hpp"

namespace ramp::rt {
namespace {

// One push + pop on the same thread: the cost of the operations themselves.
void BM_RingPushPopSameThread(benchmark::State& state) {
  SpscRing<std::uint64_t> ring(1024);
  std::uint64_t v = 0;
  for (auto _ : state) {
    (void)ring.try_push(v);
    (void)ring.try_pop(v);
    benchmark::DoNotOptimize(v);
  }
}
BENCHMARK(BM_RingPushPopSameThread);

// Round trip between two threads through two rings; the reported time is one
// round trip (two cross-core hand-offs).
void BM_RingPingPongTwoThreads(benchmark::State& state) {
  SpscRing<std::uint64_t> there(64), back(64);
  std::atomic<bool> done{false};
  std::thread echo([&] {
    std::uint64_t v = 0;
    while (!done.load(std::memory_order_relaxed)) {
      if (there.try_pop(v)) {
        while (!back.try_push(v)) {
        }
      }
    }
  });
  std::uint64_t v = 0;
  for (auto _ : state) {
    while (!there.try_push(v)) {
    }
    while (!back.try_pop(v)) {
    }
    ++v;
  }
  done = true;
  echo.join();
}
BENCHMARK(BM_RingPingPongTwoThreads)->UseRealTime();

struct MapSizedSnapshot {
  std::array<std::uint8_t, 64 * 1024> bytes{};
};

// The mailbox hand-off itself (publish + take), independent of snapshot size.
void BM_MailboxPublishTake(benchmark::State& state) {
  Mailbox<MapSizedSnapshot> box;
  std::uint64_t taken = 0;
  for (auto _ : state) {
    box.back().bytes[0] = static_cast<std::uint8_t>(taken);
    box.publish();
    taken += box.try_take() ? 1 : 0;
    benchmark::DoNotOptimize(box.front().bytes[0]);
  }
  state.counters["taken"] = static_cast<double>(taken);
}
BENCHMARK(BM_MailboxPublishTake);

// Writer on another thread publishing continuously; the reader's try_take +
// first-byte read. Measures the cost the planner pays to get the newest map.
void BM_MailboxTakeUnderConcurrentWrites(benchmark::State& state) {
  Mailbox<MapSizedSnapshot> box;
  std::atomic<bool> done{false};
  std::thread writer([&] {
    std::uint8_t n = 0;
    while (!done.load(std::memory_order_relaxed)) {
      box.back().bytes[0] = ++n;
      box.publish();
    }
  });
  std::uint64_t fresh = 0;
  for (auto _ : state) {
    fresh += box.try_take() ? 1 : 0;
    benchmark::DoNotOptimize(box.front().bytes[0]);
  }
  done = true;
  writer.join();
  state.counters["fresh_fraction"] =
      benchmark::Counter(static_cast<double>(fresh), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_MailboxTakeUnderConcurrentWrites)->UseRealTime();

class IdleTask final : public CyclicTask {
 public:
  void on_cycle(const CycleInfo&) noexcept override {}
};

// Wake-up latency of the cyclic thread (best-effort set-up: SCHED_FIFO if the
// machine grants it) over state.range(1) seconds at state.range(0) Hz.
void BM_CyclicWakeupLatency(benchmark::State& state) {
  const std::int64_t hz = state.range(0);
  const std::int64_t seconds = state.range(1);
  CyclicStats* stats = nullptr;
  IdleTask task;
  CyclicThread thread(ThreadAttrs{.name = "bench-cyclic", .fifo_priority = 80},
                      SetupMode::kBestEffort, kNsPerS / hz, task);
  for (auto _ : state) {
    thread.start();
    std::this_thread::sleep_for(std::chrono::seconds(seconds));
    thread.request_stop();
    thread.join();
  }
  stats = const_cast<CyclicStats*>(&thread.stats());
  const auto& h = stats->wakeup_latency_ns;
  state.counters["cycles"] = static_cast<double>(h.count());
  state.counters["p50_us"] = h.percentile_ns(0.50) / 1e3;
  state.counters["p99_us"] = h.percentile_ns(0.99) / 1e3;
  state.counters["p999_us"] = h.percentile_ns(0.999) / 1e3;
  state.counters["max_us"] = h.max_ns() / 1e3;
  state.counters["overruns"] = static_cast<double>(stats->overruns.load());
}
BENCHMARK(BM_CyclicWakeupLatency)
    ->Args({20, 10})
    ->Args({1000, 10})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace
}  // namespace ramp::rt

BENCHMARK_MAIN();
