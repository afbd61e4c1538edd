#include <gtest/gtest.h>

#include "ramp/rt/allocation_counter.hpp"
#include "ramp/rt/monotonic_clock.hpp"
#include "ramp/rt/stage_timer.hpp"

namespace ramp::rt {
namespace {

// Spins until at least d_ns have passed since the call.
void spin_ns(std::int64_t d_ns) {
  const std::int64_t until = monotonic_now_ns() + d_ns;
  while (monotonic_now_ns() < until) {
  }
}

TEST(ScopedStageTimer, RecordsTheScopeOnceAtItsEnd) {
  StageTiming t;
  EXPECT_EQ(t.last(), -1);
  const std::int64_t before = monotonic_now_ns();
  {
    ScopedStageTimer timer(t);
    EXPECT_GE(timer.start_ns(), before);
    spin_ns(200'000);
    EXPECT_EQ(t.ns.count(), 0u);  // nothing before the scope ends
  }
  const std::int64_t after = monotonic_now_ns();
  EXPECT_EQ(t.ns.count(), 1u);
  EXPECT_GE(t.last(), 200'000);  // at least the spin
  EXPECT_LE(t.last(), after - before);
}

TEST(ScopedStageTimer, StopRecordsNowAndOnlyOnce) {
  StageTiming t;
  std::int64_t end = 0;
  {
    ScopedStageTimer timer(t);
    end = timer.stop();
    EXPECT_EQ(t.ns.count(), 1u);
    EXPECT_EQ(t.last(), end - timer.start_ns());
    spin_ns(100'000);
    EXPECT_EQ(timer.stop(), end);  // a second stop keeps the first end
  }
  EXPECT_EQ(t.ns.count(), 1u);  // the destructor recorded nothing more
  EXPECT_LE(end, monotonic_now_ns());
}

TEST(ScopedStageTimer, AllocatesNothing) {
  StageTiming t;
  const auto before = allocations_on_this_thread();
  for (int i = 0; i < 1000; ++i) {
    ScopedStageTimer timer(t);
  }
  EXPECT_EQ(allocations_on_this_thread() - before, 0u);
  EXPECT_EQ(t.ns.count(), 1000u);
}

}  // namespace
}  // namespace ramp::rt
