// The phase locker on synthetic event times: a schedule stepped by hand
// (deadline, loop end, newest event), no clock, no thread.
#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "ramp/rt/phase_lock.hpp"

namespace ramp::rt {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kPeriod = 50 * kMs;
constexpr std::int64_t kLoop = 5 * kMs;  // each cycle's work

PhaseLockParams params() {
  return {.period_ns = kPeriod,
          .offset_ns = kMs / 2,
          .max_step_ns = kPeriod / 20,
          .max_event_age_ns = kPeriod,
          .lock_window_ns = kPeriod / 20,
          .capture_ns = kPeriod / 4,
          .relock_events = 8};
}

// What a run of the schedule did, cycle by cycle.
struct Schedule {
  std::vector<std::int64_t> periods;   // next deadline - this deadline
  std::vector<std::int64_t> after_ns;  // deadline - newest event before it (-1: none)
  PhaseLockStats stats;
};

// Events at the times `event_at(k)` for k = 0, 1, ... (increasing; < 0: the
// sensor is silent from k on). Each cycle sees the newest event before its
// loop ended.
Schedule simulate(int cycles, const std::function<std::int64_t(int)>& event_at) {
  PhaseLocker locker(params());
  Schedule r;
  std::int64_t deadline = 3 * kPeriod;
  int k = 0;
  std::int64_t newest = 0;
  for (int c = 0; c < cycles; ++c) {
    const std::int64_t end = deadline + kLoop;
    std::int64_t before = 0;
    while (event_at(k) >= 0 && event_at(k) <= end) {
      if (event_at(k) <= deadline) before = event_at(k);
      newest = event_at(k++);
    }
    r.after_ns.push_back(before > 0 ? deadline - before : -1);
    const std::int64_t next = deadline + kPeriod + locker.shift_ns(deadline, end, newest, r.stats);
    r.periods.push_back(next - deadline);
    deadline = next;
  }
  return r;
}

void expect_bounded(const Schedule& r) {
  for (const std::int64_t p : r.periods) {
    EXPECT_GE(p, kPeriod - params().max_step_ns);
    EXPECT_LE(p, kPeriod + params().max_step_ns);
  }
}

TEST(PhaseLock, ConvergesToJustAfterTheEvent) {
  const Schedule r = simulate(80, [](int k) { return 17 * kMs + k * kPeriod; });
  expect_bounded(r);
  // Locked: each cycle starts offset_ns after its event, the period kept.
  for (std::size_t c = 40; c < r.after_ns.size(); ++c) {
    EXPECT_NEAR(static_cast<double>(r.after_ns[c]), static_cast<double>(params().offset_ns),
                0.05 * kMs);
    EXPECT_NEAR(static_cast<double>(r.periods[c]), static_cast<double>(kPeriod), 0.05 * kMs);
  }
  EXPECT_EQ(r.stats.locked.load(), 1u);
  EXPECT_GT(r.stats.shifted.load(), 0u);
}

TEST(PhaseLock, StepsAreBoundedWhateverTheEvents) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<std::int64_t> gap(1 * kMs, 120 * kMs);
  std::vector<std::int64_t> t{1};
  for (int i = 0; i < 400; ++i) t.push_back(t.back() + gap(rng));
  const Schedule r =
      simulate(300, [&](int k) { return k < static_cast<int>(t.size()) ? t[k] : -1; });
  expect_bounded(r);
  EXPECT_GT(r.stats.shifted.load(), 0u);
}

TEST(PhaseLock, SilentSensorKeepsTheGrid) {
  const Schedule none = simulate(40, [](int) { return -1; });
  for (const std::int64_t p : none.periods) EXPECT_EQ(p, kPeriod);
  EXPECT_EQ(none.stats.no_reference.load(), 40u);
  EXPECT_EQ(none.stats.shifted.load(), 0u);
  // A sensor that falls silent after locking: the cycle goes on at its period.
  const Schedule stops = simulate(80, [](int k) { return k < 40 ? 17 * kMs + k * kPeriod : -1; });
  for (std::size_t c = 45; c < stops.periods.size(); ++c) EXPECT_EQ(stops.periods[c], kPeriod);
}

TEST(PhaseLock, FollowsADriftingRateAndRelocksAfterAJump) {
  // 0.2 % slower than the schedule: 0.1 ms later each period, followed.
  const Schedule drift =
      simulate(200, [](int k) { return 17 * kMs + k * (kPeriod + kPeriod / 500); });
  expect_bounded(drift);
  for (std::size_t c = 60; c < drift.after_ns.size(); ++c) {
    EXPECT_NEAR(static_cast<double>(drift.after_ns[c]), static_cast<double>(params().offset_ns),
                0.5 * kMs);
  }
  // The sensor's phase jumps by 20 ms (a restart): lost, then locked again.
  const Schedule jump =
      simulate(120, [](int k) { return 17 * kMs + k * kPeriod + (k >= 50 ? 20 * kMs : 0); });
  expect_bounded(jump);
  EXPECT_GE(jump.stats.relocks.load(), 1u);
  EXPECT_EQ(jump.stats.locked.load(), 1u);
  EXPECT_NEAR(static_cast<double>(jump.after_ns.back()), static_cast<double>(params().offset_ns),
              0.05 * kMs);
}

// Two events per period pair, 25 ms apart each 100 ms (a sensor that covers
// half its turn in two slices): the schedule tracks one of them, passes the
// other over, and keeps its period.
TEST(PhaseLock, TracksOneOfTwoEventsPerTwoPeriods) {
  const Schedule r =
      simulate(120, [](int k) { return 17 * kMs + (k / 2) * 2 * kPeriod + (k % 2) * 25 * kMs; });
  expect_bounded(r);
  EXPECT_EQ(r.stats.locked.load(), 1u);
  EXPECT_EQ(r.stats.relocks.load(), 0u);
  for (std::size_t c = 80; c < r.periods.size(); ++c) {
    EXPECT_NEAR(static_cast<double>(r.periods[c]), static_cast<double>(kPeriod), 0.05 * kMs);
  }
  // Every other cycle starts just after the tracked event.
  int just_after = 0;
  for (std::size_t c = 80; c < r.after_ns.size(); ++c) {
    just_after += std::abs(r.after_ns[c] - params().offset_ns) < kMs / 10;
  }
  EXPECT_GE(just_after, 19);
}

TEST(PhaseLock, SmoothsJitter) {
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<std::int64_t> jitter(-kMs, kMs);
  std::vector<std::int64_t> t;
  for (int k = 0; k < 200; ++k) t.push_back(17 * kMs + k * kPeriod + jitter(rng));
  const Schedule r =
      simulate(150, [&](int k) { return k < static_cast<int>(t.size()) ? t[k] : -1; });
  expect_bounded(r);
  for (std::size_t c = 40; c < r.periods.size(); ++c) {
    // Half the error is taken: a period moves at most by the jitter's range.
    EXPECT_LE(std::abs(r.periods[c] - kPeriod), 2 * kMs);
    EXPECT_LE(std::abs(r.after_ns[c] - params().offset_ns), 3 * kMs);
  }
}

TEST(PhaseLock, RejectsBadParametersByName) {
  PhaseLockParams p = params();
  p.max_step_ns = kPeriod;
  try {
    PhaseLocker bad(p);
    FAIL() << "accepted max_step_ns = period";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_step_ns"), std::string::npos) << e.what();
  }
  p = params();
  p.period_ns = 0;
  EXPECT_THROW(PhaseLocker{p}, std::invalid_argument);
}

}  // namespace
}  // namespace ramp::rt
