#include "app/runtime/drive_faults.hpp"

#include <algorithm>
#include <cmath>

namespace ramp::app {
namespace {

std::int64_t ns_of(double s) noexcept { return static_cast<std::int64_t>(s * 1e9); }

}  // namespace

DriveFaultParams DriveFaultParams::from(const Settings& s) noexcept {
  const WatchdogParams& w = s.watchdog;
  return {.clear_s = w.fault_clear_s,
          .bus_off_latch_count = w.bus_off_latch_count,
          .bus_off_window_s = w.bus_off_latch_window_s,
          .max_speed_mps = s.vehicle.max_wheel_speed_mps,
          .speed_margin_mps = w.wheel_speed_margin_mps,
          .mismatch_mps = w.wheel_mismatch_mps,
          .mismatch_s = w.wheel_mismatch_s};
}

DriveFaultMonitor::DriveFaultMonitor(const DriveFaultParams& p) noexcept : p_(p) {
  p_.bus_off_latch_count =
      std::clamp(p_.bus_off_latch_count, 1, static_cast<int>(bus_off_onsets_ns_.size()));
}

// A bus-off onset (its rising edge) joins the ring; the latch trips when the
// count-th latest onset is within the window.
bool DriveFaultMonitor::bus_off_repeated(bool bus_off, std::int64_t now_ns) noexcept {
  const bool onset = bus_off && !bus_off_before_;
  bus_off_before_ = bus_off;
  if (!onset) return false;
  const std::size_t n = bus_off_onsets_ns_.size();
  bus_off_onsets_ns_[bus_off_next_] = now_ns;
  bus_off_next_ = (bus_off_next_ + 1) % n;
  const auto count = static_cast<std::size_t>(p_.bus_off_latch_count);
  const std::int64_t oldest = bus_off_onsets_ns_[(bus_off_next_ + n - count) % n];
  return oldest != 0 && now_ns - oldest <= ns_of(p_.bus_off_window_s);
}

std::uint32_t DriveFaultMonitor::seen_now(const hal::WheelFeedback& fb, hal::WheelPhase phase,
                                          WheelSpeeds commanded, std::int64_t now_ns) noexcept {
  std::uint32_t seen = 0;
  for (std::size_t i = 0; i < kDriveFaults.size(); ++i) {
    if ((fb.faults & kDriveFaults[i].wheel_bits) != 0) seen |= 1u << i;
  }
  if (bus_off_repeated((fb.faults & hal::kWheelFaultBusOff) != 0, now_ns)) {
    seen |= 1u << drive_fault_index(DriveFault::kBusOffRepeated);
  }
  // Measured speeds mean something only from running drives.
  if (phase != hal::WheelPhase::kOperational || !fb.velocity_fresh()) {
    mismatch_since_ns_ = 0;
    return seen;
  }
  const double measured[2] = {fb.left_mps(), fb.right_mps()};
  const double wanted[2] = {commanded.left_mps, commanded.right_mps};
  bool far = false;
  for (int w = 0; w < 2; ++w) {
    if (!(std::abs(measured[w]) <= p_.max_speed_mps + p_.speed_margin_mps)) {
      seen |= 1u << drive_fault_index(DriveFault::kSpeedBeyondLimit);
    }
    far |= p_.mismatch_mps > 0.0 && std::abs(measured[w] - wanted[w]) > p_.mismatch_mps;
  }
  if (!far) {
    mismatch_since_ns_ = 0;
  } else if (mismatch_since_ns_ == 0) {
    mismatch_since_ns_ = now_ns;
  }
  if (mismatch_since_ns_ != 0 && now_ns - mismatch_since_ns_ >= ns_of(p_.mismatch_s)) {
    seen |= 1u << drive_fault_index(DriveFault::kSpeedFarFromCommand);
  }
  return seen;
}

DriveFaultVerdict DriveFaultMonitor::observe(const hal::WheelFeedback& fb, hal::WheelPhase phase,
                                             WheelSpeeds commanded, std::int64_t now_ns) noexcept {
  const std::uint32_t seen = seen_now(fb, phase, commanded, now_ns);
  DriveFaultVerdict v;
  for (std::size_t i = 0; i < kDriveFaults.size(); ++i) {
    if ((seen >> i) & 1u) {
      last_seen_ns_[i] = now_ns;
      if (kDriveFaults[i].latched) latched_[i] = true;
    }
    // Held while its cause lasts and fault_clear_s after; a latch until re-armed.
    const bool active =
        latched_[i] || (last_seen_ns_[i] != 0 && now_ns - last_seen_ns_[i] <= ns_of(p_.clear_s));
    if (active && !active_[i]) v.onsets |= 1u << i;
    active_[i] = active;
    if (active && v.stop == DriveFault::kCount) v.stop = kDriveFaults[i].fault;
  }
  return v;
}

void DriveFaultMonitor::rearm() noexcept {
  latched_.fill(false);
  bus_off_onsets_ns_.fill(0);
}

bool DriveFaultMonitor::latched() const noexcept {
  return std::any_of(latched_.begin(), latched_.end(), [](bool l) { return l; });
}

DriveState wheel_drive_state(hal::WheelIo io, hal::WheelPhase phase, bool up_once,
                             DriveFault fault) noexcept {
  if (fault != DriveFault::kCount) return drive_fault_info(fault).state;
  switch (phase) {
    case hal::WheelPhase::kOperational:
      return io == hal::WheelIo::kOk ? DriveState::kDriving : DriveState::kDriveFault;
    case hal::WheelPhase::kFault:
      return DriveState::kDriveFault;
    case hal::WheelPhase::kRecovering:
      // Never up yet: no peer at start-up is waiting, not a lost link.
      return up_once ? DriveState::kCanDown : DriveState::kCanStarting;
    case hal::WheelPhase::kInactive:
    case hal::WheelPhase::kBringUp:
      return DriveState::kCanStarting;
  }
  return DriveState::kCanDown;
}

}  // namespace ramp::app
