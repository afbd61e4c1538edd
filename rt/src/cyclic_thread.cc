#include "ramp/rt/cyclic_thread.hpp"

#include <stdexcept>

#include "ramp/rt/monotonic_clock.hpp"

namespace ramp::rt {
void run_cyclic_loop(std::int64_t period_ns, CyclicTask& task, CyclicStats& stats,
                     const std::atomic<bool>& stop, std::int64_t start_ns,
                     PhaseReference* phase) noexcept {
  std::int64_t deadline = start_ns > 0 ? start_ns : monotonic_now_ns() + period_ns;
  CycleInfo info;
  info.period_ns = period_ns;
  while (!stop.load(std::memory_order_acquire)) {
    sleep_until_ns(deadline);
    const std::int64_t wake = monotonic_now_ns();
    info.deadline_ns = deadline;
    info.wake_ns = wake;
    task.on_cycle(info);
    const std::int64_t end = monotonic_now_ns();
    stats.wakeup_latency_ns.record(wake - deadline);
    stats.loop_time_ns.record(end - wake);
    ++stats.cycles;
    ++info.cycle;

    deadline += period_ns;
    if (phase != nullptr) {
      deadline += phase->locker.shift_ns(info.deadline_ns, end, phase->events.load(), stats.phase);
    }
    if (end > deadline) {
      // Overrun: skip every grid point already in the past, stay on the grid.
      const std::int64_t missed = (end - deadline) / period_ns + 1;
      deadline += missed * period_ns;
      ++stats.overruns;
      stats.skipped_periods += static_cast<std::uint64_t>(missed);
      const std::int64_t late_ns = wake - info.deadline_ns, loop_ns = end - wake;
      ++(late_ns > loop_ns ? stats.overruns_late_wakeup : stats.overruns_long_loop);
      stats.last_overrun_wakeup_us.set(static_cast<std::uint64_t>(late_ns / 1000));
      stats.last_overrun_loop_us.set(static_cast<std::uint64_t>(loop_ns / 1000));
    }
  }
}

CyclicThread::CyclicThread(ThreadAttrs attrs, SetupMode mode, std::int64_t period_ns,
                           CyclicTask& task)
    : attrs_(std::move(attrs)), mode_(mode), period_ns_(period_ns), task_(task) {
  if (period_ns <= 0) throw std::invalid_argument("CyclicThread period must be > 0 ns");
}

CyclicThread::~CyclicThread() {
  request_stop();
  join();
}

void CyclicThread::lock_phase(ValueReader<std::int64_t> events, const PhaseLockParams& params) {
  if (params.period_ns != period_ns_) {
    throw std::invalid_argument("CyclicThread::lock_phase: params.period_ns is not the period");
  }
  phase_.emplace(PhaseReference{std::move(events), PhaseLocker(params)});
}

void CyclicThread::start(std::int64_t first_deadline_ns) {
  stop_.store(false, std::memory_order_release);
  thread_ = std::make_unique<RtThread>(attrs_, mode_, [this, first_deadline_ns] {
    run_cyclic_loop(period_ns_, task_, stats_, stop_, first_deadline_ns,
                    phase_ ? &*phase_ : nullptr);
  });
}

void CyclicThread::join() {
  if (thread_) thread_->join();
}

}  // namespace ramp::rt
