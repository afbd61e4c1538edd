#include "ramp/rt/thread_setup.hpp"

#include <gtest/gtest.h>
#include <pthread.h>

#include <atomic>
#include <cstring>

namespace ramp::rt {
namespace {

TEST(RtThread, BestEffortAlwaysRunsTheBody) {
  std::atomic<bool> ran{false};
  char name[16] = {};
  {
    RtThread t(ThreadAttrs{.name = "ramp-test", .cpu = 0, .fifo_priority = 10},
               SetupMode::kBestEffort, [&] {
                 pthread_getname_np(pthread_self(), name, sizeof(name));
                 ran = true;
               });
    const auto& r = t.report();
    // Either the machine granted each step, or there is one warning per refusal.
    EXPECT_EQ(static_cast<int>(r.warnings.size()), (r.fifo ? 0 : 1) + (r.pinned ? 0 : 1));
  }
  EXPECT_TRUE(ran.load());
  EXPECT_STREQ(name, "ramp-test");
}

TEST(RtThread, StrictEitherSucceedsOrThrowsWithoutRunning) {
  std::atomic<bool> ran{false};
  try {
    RtThread t(ThreadAttrs{.name = "ramp-strict", .fifo_priority = 10}, SetupMode::kStrict,
               [&] { ran = true; });
    t.join();
    EXPECT_TRUE(t.report().fifo);
    EXPECT_TRUE(ran.load());
  } catch (const SetupError& e) {
    EXPECT_NE(std::strstr(e.what(), "SCHED_FIFO"), nullptr) << e.what();
    EXPECT_FALSE(ran.load()) << "strict mode must not run the body after a refused step";
  }
}

TEST(RtThread, OffModeSkipsSetup) {
  std::atomic<bool> ran{false};
  RtThread t(ThreadAttrs{.name = "ramp-off", .fifo_priority = 99}, SetupMode::kOff,
             [&] { ran = true; });
  t.join();
  EXPECT_TRUE(ran.load());
  EXPECT_FALSE(t.report().fifo);
  EXPECT_TRUE(t.report().warnings.empty());
}

TEST(ProcessMemory, BestEffortReportsWhatItGot) {
  const SetupReport r = setup_process_memory(SetupMode::kBestEffort, 1u << 20);
  EXPECT_EQ(r.memory_locked, r.warnings.empty());
}

}  // namespace
}  // namespace ramp::rt
