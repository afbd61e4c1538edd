// A thread that runs a task on a fixed time grid with absolute deadlines.
//
// Wake-ups use clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME), so periods do
// not drift. Every cycle records the wake-up latency (wake time - deadline)
// and the loop time (task duration) into lock-free histograms. A cycle that
// ends after the next deadline is an overrun: the whole missed periods are
// skipped and the loop stays on the original grid (no catch-up bursts).
// With a phase reference (lock_phase) the grid's phase follows an event, the
// period kept within bounds (phase_lock.hpp).
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>

#include "ramp/rt/channel.hpp"
#include "ramp/rt/counter.hpp"
#include "ramp/rt/latency_histogram.hpp"
#include "ramp/rt/phase_lock.hpp"
#include "ramp/rt/thread_setup.hpp"

namespace ramp::rt {

struct CycleInfo {
  std::uint64_t cycle = 0;       // cycles run so far (0 first)
  std::int64_t deadline_ns = 0;  // this cycle's grid point (CLOCK_MONOTONIC)
  std::int64_t wake_ns = 0;      // when the thread actually woke
  std::int64_t period_ns = 0;
};

// The work of one cycle. Called on the cyclic thread: must be real-time safe
// (no allocation, locks, logging or blocking I/O).
class CyclicTask {
 public:
  virtual ~CyclicTask() = default;
  virtual void on_cycle(const CycleInfo& info) noexcept = 0;
};

// Counters any thread may read while the loop runs.
struct CyclicStats {
  LatencyHistogram wakeup_latency_ns;
  LatencyHistogram loop_time_ns;
  Counter cycles;
  Counter overruns;
  Counter skipped_periods;
  // What made each overrun: the thread woke late (it did not get the CPU:
  // another thread, the kernel, the hypervisor) or the cycle's own work was
  // long. The larger of the two names it; the last one's figures are kept.
  Counter overruns_late_wakeup;
  Counter overruns_long_loop;
  Counter last_overrun_wakeup_us;  // gauge
  Counter last_overrun_loop_us;    // gauge
  PhaseLockStats phase;            // with a phase reference only

  template <class V>
  void visit(V& v) const {
    v.counter("cycles", cycles, "cycles", "cycles run");
    v.counter("overruns", overruns, "cycles", "cycles that ended after the next deadline");
    v.counter("skipped_periods", skipped_periods, "periods", "periods skipped after overruns");
    v.counter("overruns_late_wakeup", overruns_late_wakeup, "cycles",
              "overruns mostly from waking late (the CPU was elsewhere)");
    v.counter("overruns_long_loop", overruns_long_loop, "cycles",
              "overruns mostly from the cycle's own work");
    v.counter("last_overrun_wakeup_us", last_overrun_wakeup_us, "us",
              "wake-up lateness of the last overrun");
    v.counter("last_overrun_loop_us", last_overrun_loop_us, "us", "loop time of the last overrun");
    phase.visit(v);
  }
};

// What the grid's phase follows: the newest event's time (CLOCK_MONOTONIC,
// one writer elsewhere) and the locker that turns it into deadline shifts.
struct PhaseReference {
  ValueReader<std::int64_t> events;
  PhaseLocker locker;
};

// The loop itself, on the calling thread, until `stop` becomes true. The
// first deadline is start_ns (<= 0: one period from now). phase: null keeps
// the grid's phase.
void run_cyclic_loop(std::int64_t period_ns, CyclicTask& task, CyclicStats& stats,
                     const std::atomic<bool>& stop, std::int64_t start_ns = 0,
                     PhaseReference* phase = nullptr) noexcept;

class CyclicThread {
 public:
  // Configuration time. period_ns > 0, else std::invalid_argument.
  CyclicThread(ThreadAttrs attrs, SetupMode mode, std::int64_t period_ns, CyclicTask& task);
  ~CyclicThread();
  CyclicThread(const CyclicThread&) = delete;
  CyclicThread& operator=(const CyclicThread&) = delete;

  // Configuration time, before start(): the grid's phase follows `events`
  // (params.period_ns must be the thread's period, else std::invalid_argument).
  void lock_phase(ValueReader<std::int64_t> events, const PhaseLockParams& params);
  // Starts the thread (throws SetupError in strict mode if set-up fails).
  void start(std::int64_t first_deadline_ns = 0);
  // Any thread; the loop ends after its current cycle.
  void request_stop() noexcept { stop_.store(true, std::memory_order_release); }
  void join();

  [[nodiscard]] const CyclicStats& stats() const noexcept { return stats_; }
  [[nodiscard]] std::int64_t period_ns() const noexcept { return period_ns_; }
  [[nodiscard]] const SetupReport* setup_report() const noexcept {
    return thread_ ? &thread_->report() : nullptr;
  }

 private:
  ThreadAttrs attrs_;
  SetupMode mode_;
  std::int64_t period_ns_;
  CyclicTask& task_;
  CyclicStats stats_;
  std::atomic<bool> stop_{false};
  std::optional<PhaseReference> phase_;
  std::unique_ptr<RtThread> thread_;
};

}  // namespace ramp::rt
