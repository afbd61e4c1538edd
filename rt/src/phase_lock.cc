#include "ramp/rt/phase_lock.hpp"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace ramp::rt {
namespace {

void require(bool ok, const char* field, std::int64_t value, const char* allowed) {
  if (!ok) {
    throw std::invalid_argument(std::string("PhaseLockParams.") + field + " = " +
                                std::to_string(value) + ": must be " + allowed);
  }
}

}  // namespace

PhaseLocker::PhaseLocker(const PhaseLockParams& p) : p_(p) {
  require(p.period_ns > 0, "period_ns", p.period_ns, "> 0");
  require(p.offset_ns >= 0 && p.offset_ns < p.period_ns, "offset_ns", p.offset_ns,
          "in [0, period_ns)");
  require(p.max_step_ns > 0 && 2 * p.max_step_ns < p.period_ns, "max_step_ns", p.max_step_ns,
          "in (0, period_ns / 2)");
  require(p.max_event_age_ns > 0, "max_event_age_ns", p.max_event_age_ns, "> 0");
  require(p.lock_window_ns > 0, "lock_window_ns", p.lock_window_ns, "> 0");
  require(p.capture_ns >= p.lock_window_ns && 2 * p.capture_ns <= p.period_ns, "capture_ns",
          p.capture_ns, "in [lock_window_ns, period_ns / 2]");
  require(p.relock_events >= 1, "relock_events", p.relock_events, ">= 1");
}

// d modulo the period, in [-period / 2, period / 2).
std::int64_t PhaseLocker::wrapped(std::int64_t d_ns) const noexcept {
  const std::int64_t half = p_.period_ns / 2;
  std::int64_t r = (d_ns + half) % p_.period_ns;
  if (r < 0) r += p_.period_ns;
  return r - half;
}

// Whether to follow an event at this phase error: always while seeking the
// lock; while tracking, only within the capture window, and again after
// relock_events in a row outside it (then the lock is sought anew).
bool PhaseLocker::follow(std::int64_t error_ns, PhaseLockStats& stats) noexcept {
  if (std::abs(error_ns) <= p_.capture_ns) {
    tracking_ = true;
    outside_ = 0;
    return true;
  }
  if (!tracking_) return true;
  if (++outside_ < p_.relock_events) {
    ++stats.passed_over;
    return false;
  }
  tracking_ = false;
  outside_ = 0;
  ++stats.relocks;
  stats.locked.set(0);
  return true;
}

std::int64_t PhaseLocker::shift_ns(std::int64_t deadline_ns, std::int64_t now_ns,
                                   std::int64_t event_ns, PhaseLockStats& stats) noexcept {
  const bool fresh =
      event_ns > 0 && event_ns != last_event_ns_ && now_ns - event_ns <= p_.max_event_age_ns;
  if (!fresh) {
    ++stats.no_reference;
    return 0;
  }
  last_event_ns_ = event_ns;
  const std::int64_t error = wrapped(event_ns + p_.offset_ns - deadline_ns);
  if (!follow(error, stats)) return 0;
  last_error_ns_ = error;
  stats.locked.set(std::abs(error) < p_.lock_window_ns ? 1 : 0);
  // Half the error: a jittery reference is followed at half its jitter; the
  // bound keeps every period within max_step_ns of period_ns.
  const std::int64_t step = std::clamp(last_error_ns_ / 2, -p_.max_step_ns, p_.max_step_ns);
  if (step != 0) ++stats.shifted;
  return step;
}

}  // namespace ramp::rt
