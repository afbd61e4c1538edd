// Locks a periodic schedule's phase to a reference event (a sensor's data
// becoming ready) without changing its period: after each cycle the next
// deadline moves towards "offset_ns after the newest event", by half the
// phase error and never more than max_step_ns, so every period stays within
// period_ns +- max_step_ns. The error is taken modulo the period. Once an
// event falls within capture_ns of its target the schedule tracks that event
// alone: events outside the window (a second event per period, an outlier)
// are passed over, unless relock_events of them come in a row (the reference
// moved: the lock is sought again). A drifting reference is followed, a
// jittery one smoothed. An event older than max_event_age_ns, or none since
// the last cycle, moves nothing: a silent reference leaves the schedule on
// its grid, it never waits for an event.
// Pure arithmetic on the caller's clock values: noexcept, no allocation.
#pragma once

#include <cstdint>

#include "ramp/rt/counter.hpp"

namespace ramp::rt {

struct PhaseLockParams {
  std::int64_t period_ns = 0;         // the schedule's period, kept
  std::int64_t offset_ns = 0;         // target: a cycle starts this long after the event
  std::int64_t max_step_ns = 0;       // the most one deadline moves (> 0, < period / 2)
  std::int64_t max_event_age_ns = 0;  // older events are no reference (> 0)
  // |phase error| below this counts as locked (> 0).
  std::int64_t lock_window_ns = 0;
  // Tracking: events farther than this from their target are passed over
  // (>= lock_window_ns, <= period / 2).
  std::int64_t capture_ns = 0;
  int relock_events = 1;  // events outside the window in a row that end tracking (>= 1)
};

// Any thread may read; the schedule's thread writes.
struct PhaseLockStats {
  Counter shifted;       // cycles whose next deadline moved
  Counter no_reference;  // cycles without a fresh event: left on the grid
  Counter passed_over;   // fresh events outside the capture window while tracking
  Counter relocks;       // times tracking ended (the reference's rate or phase changed)
  Counter locked;        // gauge: 1 while |phase error| < lock_window_ns

  template <class V>
  void visit(V& v) const {
    v.counter("phase_shifted", shifted, "cycles",
              "cycles whose next start moved towards the reference");
    v.counter("phase_no_reference", no_reference, "cycles",
              "cycles without a fresh reference event: kept on the grid");
    v.counter("phase_passed_over", passed_over, "events",
              "reference events outside the capture window while tracking: not followed");
    v.counter("phase_relocks", relocks, "times",
              "phase lock lost (reference rate or phase changed)");
    v.counter("phase_locked", locked, "", "1: the cycle starts just after its reference event");
  }
};

class PhaseLocker {
 public:
  // Configuration time: std::invalid_argument naming the bad field.
  explicit PhaseLocker(const PhaseLockParams& p);

  // After the cycle whose deadline was deadline_ns, at now_ns, with the
  // newest reference event at event_ns (<= 0: none yet): what to add to the
  // next deadline (deadline_ns + period_ns), within +- max_step_ns.
  std::int64_t shift_ns(std::int64_t deadline_ns, std::int64_t now_ns, std::int64_t event_ns,
                        PhaseLockStats& stats) noexcept;

  // The phase error of the last fresh event: how much later than deadline_ns
  // the cycle should have started, within [-period / 2, period / 2).
  [[nodiscard]] std::int64_t last_error_ns() const noexcept { return last_error_ns_; }

 private:
  [[nodiscard]] std::int64_t wrapped(std::int64_t d_ns) const noexcept;
  bool follow(std::int64_t error_ns, PhaseLockStats& stats) noexcept;

  PhaseLockParams p_;
  std::int64_t last_event_ns_ = 0;
  std::int64_t last_error_ns_ = 0;
  bool tracking_ = false;  // an event fell within capture_ns: follow that one
  int outside_ = 0;        // tracking: events outside the window in a row
};

}  // namespace ramp::rt
