// TbbWorkerSetup: a worker entering the arena gets the configured SCHED_FIFO
// priority and CPU set, or the refusal is counted and reported (non-root CI,
// qemu); the calling thread is left alone.
#include <gtest/gtest.h>
#include <oneapi/tbb/task_arena.h>
#include <oneapi/tbb/task_group.h>
#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "ramp/rt/tbb_worker_setup.hpp"

namespace ramp::rt {
namespace {

struct Seen {
  int policy = -1;
  int priority = -1;
  bool on_cpu0_only = false;
};

Seen this_thread() {
  Seen s;
  sched_param p{};
  pthread_getschedparam(pthread_self(), &s.policy, &p);
  s.priority = p.sched_priority;
  cpu_set_t set;
  CPU_ZERO(&set);
  if (pthread_getaffinity_np(pthread_self(), sizeof set, &set) == 0) {
    s.on_cpu0_only = CPU_ISSET(0, &set) && CPU_COUNT(&set) == 1;
  }
  return s;
}

// Runs two tasks in the arena that wait for each other, so that the second
// must run on a worker; on_worker(thread index) runs inside each task.
template <class F>
void run_on_a_worker(tbb::task_arena& arena, F on_worker) {
  std::atomic<int> started{0};
  arena.execute([&] {
    tbb::task_group g;
    for (int i = 0; i < 2; ++i) {
      g.run([&] {
        started.fetch_add(1);
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
        while (started.load() < 2 && std::chrono::steady_clock::now() < deadline) {
          std::this_thread::yield();
        }
        on_worker(tbb::this_task_arena::current_thread_index());
      });
    }
    g.wait();
  });
}

TEST(TbbWorkerSetup, WorkerGetsPriorityAndCpusOrTheRefusalIsCounted) {
  tbb::task_arena arena(2);
  TbbWorkerSetup setup(arena, {.name = "ramp-test-w", .cpus = {0}, .fifo_priority = 1},
                       SetupMode::kBestEffort);
  const Seen caller_before = this_thread();
  Seen worker;
  std::atomic<bool> got_worker{false};
  run_on_a_worker(arena, [&](int index) {
    if (index > 0) {  // 0 is the calling thread's slot
      worker = this_thread();
      got_worker.store(true);
    }
  });
  ASSERT_TRUE(got_worker.load()) << "no worker joined the arena";
  EXPECT_EQ(setup.workers_configured(), 1u);
  if (setup.refusals() == 0) {
    EXPECT_EQ(worker.policy, SCHED_FIFO);
    EXPECT_EQ(worker.priority, 1);
    EXPECT_TRUE(worker.on_cpu0_only);
    EXPECT_TRUE(setup.warnings().empty());
  } else {
    EXPECT_FALSE(setup.warnings().empty());
  }
  const Seen caller_after = this_thread();
  EXPECT_EQ(caller_after.policy, caller_before.policy) << "the calling thread is not touched";
  setup.throw_if_refused();  // best-effort: never throws
}

TEST(TbbWorkerSetup, StrictRefusalSurfacesOnTheOwnersThread) {
  tbb::task_arena arena(2);
  // Priority 100 is beyond SCHED_FIFO's range: always refused (EINVAL).
  TbbWorkerSetup setup(arena, {.name = "ramp-test-s", .fifo_priority = 100}, SetupMode::kStrict);
  run_on_a_worker(arena, [](int) {});
  ASSERT_GE(setup.refusals(), 1u);
  EXPECT_THROW(setup.throw_if_refused(), SetupError);
}

}  // namespace
}  // namespace ramp::rt
