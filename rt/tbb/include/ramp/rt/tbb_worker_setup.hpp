// Real-time settings for the TBB worker threads of one arena: each worker
// that enters the arena gets the configured SCHED_FIFO priority, CPU set and
// name, once per thread (later entries cost one thread_local compare: no
// syscall, no allocation). Threads that call arena.execute() themselves
// (the control thread) are left alone: they own their settings.
//
//   tbb::task_arena arena(4);
//   rt::TbbWorkerSetup setup(arena, {.name = "ramp-plan-w", .cpus = {2, 3},
//                                    .fifo_priority = 79}, rt::SetupMode::kStrict);
//   ... planner warm-up runs in the arena ...
//   setup.throw_if_refused();   // strict: fail start-up if a worker was refused
//
// Best-effort: one warning per kind of refusal (priority, CPU set), counted.
// Strict: TBB's callback cannot throw, so refusals are recorded and
// throw_if_refused() raises SetupError on the owner's thread.
// Lives in ramp_rt_tbb (ramp_rt itself links only pthreads).
#pragma once

#include <oneapi/tbb/task_arena.h>
#include <oneapi/tbb/task_scheduler_observer.h>

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "ramp/rt/thread_setup.hpp"

namespace ramp::rt {

struct WorkerAttrs {
  std::string name = "ramp-worker";  // <= 15 characters
  std::vector<int> cpus;             // empty: no pinning
  int fifo_priority = 0;             // 0: SCHED_OTHER; 1..99: SCHED_FIFO
};

class TbbWorkerSetup final : public tbb::task_scheduler_observer {
 public:
  // Starts observing (tbb::task_scheduler_observer::observe(true)).
  TbbWorkerSetup(tbb::task_arena& arena, WorkerAttrs attrs, SetupMode mode);
  ~TbbWorkerSetup() override;
  TbbWorkerSetup(const TbbWorkerSetup&) = delete;
  TbbWorkerSetup& operator=(const TbbWorkerSetup&) = delete;

  void on_scheduler_entry(bool is_worker) override;

  [[nodiscard]] std::uint64_t workers_configured() const noexcept {
    return configured_.load(std::memory_order_relaxed);
  }
  [[nodiscard]] std::uint64_t refusals() const noexcept {
    return refusals_.load(std::memory_order_relaxed);
  }
  // The refusals' texts (one per kind), for the start-up report.
  [[nodiscard]] std::vector<std::string> warnings() const;
  // Strict mode: SetupError if any worker was refused. No-op otherwise.
  void throw_if_refused() const;

 private:
  void refuse(int kind, const std::string& what);

  WorkerAttrs attrs_;
  SetupMode mode_;
  std::uint64_t id_;
  std::atomic<std::uint64_t> configured_{0}, refusals_{0};
  std::atomic<bool> warned_[2] = {false, false};  // per kind: priority, CPU set
  mutable std::mutex warnings_mutex_;             // set-up time only (first entry per worker)
  std::vector<std::string> warnings_;
};

}  // namespace ramp::rt
