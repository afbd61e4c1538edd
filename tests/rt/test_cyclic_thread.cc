#include <gtest/gtest.h>

#include <vector>

#include "ramp/rt/cyclic_thread.hpp"
#include "ramp/rt/monotonic_clock.hpp"

namespace ramp::rt {
namespace {

constexpr std::int64_t kPeriodNs = 5'000'000;  // 5 ms: coarse enough for a loaded CI box

// Records every deadline; on one chosen cycle it busy-waits for 2.5 periods.
class OverrunTask final : public CyclicTask {
 public:
  explicit OverrunTask(std::uint64_t overrun_cycle) : overrun_cycle_(overrun_cycle) {
    deadlines_.reserve(64);
  }
  void on_cycle(const CycleInfo& info) noexcept override {
    if (deadlines_.size() < deadlines_.capacity()) deadlines_.push_back(info.deadline_ns);
    if (info.cycle == overrun_cycle_) {
      const std::int64_t until = monotonic_now_ns() + 5 * kPeriodNs / 2;
      while (monotonic_now_ns() < until) {
      }
    }
    if (deadlines_.size() >= 20) stop.store(true, std::memory_order_release);
  }
  std::vector<std::int64_t> deadlines_;
  std::atomic<bool> stop{false};

 private:
  std::uint64_t overrun_cycle_;
};

TEST(CyclicLoop, KeepsTheGridAfterAnInjectedOverrun) {
  OverrunTask task(/*overrun_cycle=*/5);
  CyclicStats stats;
  const std::int64_t start = monotonic_now_ns() + kPeriodNs;
  run_cyclic_loop(kPeriodNs, task, stats, task.stop, start);

  ASSERT_EQ(task.deadlines_.size(), 20u);
  // Every deadline is on the original grid: start + k * period, k increasing.
  std::int64_t last_k = -1;
  bool jumped = false;
  for (std::int64_t d : task.deadlines_) {
    ASSERT_EQ((d - start) % kPeriodNs, 0) << "deadline off the grid";
    const std::int64_t k = (d - start) / kPeriodNs;
    ASSERT_GT(k, last_k);
    if (k > last_k + 1) jumped = true;
    last_k = k;
  }
  EXPECT_TRUE(jumped) << "the overrun must skip whole periods, not burst to catch up";
  EXPECT_GE(stats.overruns.load(), 1u);
  // 2.5 periods of work from the overrun cycle's wake-up: at least the two
  // grid points inside it are skipped (more if the machine was busy).
  EXPECT_GE(stats.skipped_periods.load(), 2u);
  // Each overrun is put down to its cause; the injected one to the loop.
  EXPECT_EQ(stats.overruns_late_wakeup.load() + stats.overruns_long_loop.load(),
            stats.overruns.load());
  EXPECT_GE(stats.overruns_long_loop.load(), 1u);
  EXPECT_EQ(static_cast<std::uint64_t>(last_k) + 1,
            stats.cycles.load() + stats.skipped_periods.load())
      << "every grid point is either run or counted as skipped";
  EXPECT_EQ(stats.wakeup_latency_ns.count(), 20u);
  EXPECT_EQ(stats.loop_time_ns.count(), 20u);
  EXPECT_GE(stats.loop_time_ns.max_ns(), static_cast<std::uint64_t>(2 * kPeriodNs));
}

class CountingTask final : public CyclicTask {
 public:
  void on_cycle(const CycleInfo&) noexcept override {
    cycles.fetch_add(1, std::memory_order_relaxed);
  }
  std::atomic<int> cycles{0};
};

TEST(CyclicThread, RunsOnItsOwnThreadAndStopsOnRequest) {
  CountingTask task;
  CyclicThread thread(ThreadAttrs{.name = "test-cyclic"}, SetupMode::kBestEffort, 1'000'000, task);
  thread.start();
  while (task.cycles.load() < 10) sleep_until_ns(monotonic_now_ns() + 1'000'000);
  // A reader on another thread while the loop runs (TSan checks the counters).
  EXPECT_GE(thread.stats().cycles.load(), 1u);
  EXPECT_GE(thread.stats().wakeup_latency_ns.count(), 1u);
  thread.request_stop();
  thread.join();
  const auto after = task.cycles.load();
  EXPECT_GE(after, 10);
  EXPECT_EQ(thread.stats().cycles.load(), static_cast<std::uint64_t>(after));
}

TEST(CyclicThread, RejectsNonPositivePeriod) {
  CountingTask task;
  EXPECT_THROW(CyclicThread(ThreadAttrs{}, SetupMode::kOff, 0, task), std::invalid_argument);
}

}  // namespace
}  // namespace ramp::rt
