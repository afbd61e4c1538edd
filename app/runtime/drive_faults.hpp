// Wheel driver faults that stop the robot. The driver reports what it saw
// on the bus (hal::WheelFeedback::faults); this monitor adds the checks of
// the measured wheel speeds against the platform and the command, decides
// which fault stops the robot now, how long a fault outlives its cause, and
// which ones latch until an explicit re-arm (ramp/arm, SIGUSR1): never a
// silent resume. Each fault is described once, in kDriveFaults, for the
// monitor, the counters and the status. Real-time safe: noexcept, no
// allocation.
#pragma once

#include <array>
#include <cstdint>

#include "app/config/settings.hpp"
#include "app/runtime/controlled_stop.hpp"
#include "app/runtime/stop_reason.hpp"
#include "ramp/hal/can/wheel_command.hpp"

namespace ramp::app {

enum class DriveFault : std::uint8_t {
  kBusOff,
  kBusOffRepeated,
  kSendRefused,
  kFeedbackStale,
  kSpeedBeyondLimit,
  kSpeedFarFromCommand,
  kForeignMaster,
  kNmtNotOperational,
  kCount,  // none
};
inline constexpr std::size_t kDriveFaultKinds = static_cast<std::size_t>(DriveFault::kCount);

struct DriveFaultInfo {
  DriveFault fault;
  DriveState state;          // the stop reason shown
  std::uint16_t wheel_bits;  // hal::WheelFault bits that raise it (0: found here)
  bool latched;              // holds until re-armed
  const char* counter;       // its episode counter's name (section control)
  const char* meaning;
};

// In priority order: the first active fault is the one shown.
inline constexpr std::array<DriveFaultInfo, kDriveFaultKinds> kDriveFaults{{
    {DriveFault::kForeignMaster, DriveState::kForeignMaster, hal::kWheelFaultForeignMaster, true,
     "fault_foreign_master", "heartbeats on ramp's own NMT master COB-ID from another node"},
    {DriveFault::kBusOffRepeated, DriveState::kCanBusOffRepeated, 0, true, "fault_bus_off_repeated",
     "watchdog.bus_off_latch_count bus-offs within watchdog.bus_off_latch_window_s"},
    {DriveFault::kBusOff, DriveState::kCanBusOff, hal::kWheelFaultBusOff, false, "fault_bus_off",
     "CAN bus-off reported by the controller"},
    {DriveFault::kSendRefused, DriveState::kCanSendRefused, hal::kWheelFaultSendRefused, false,
     "fault_send_refused", "frames the CAN transport refused"},
    {DriveFault::kNmtNotOperational, DriveState::kDriveNmtNotOperational,
     hal::kWheelFaultNmtNotOperational, false, "fault_nmt_not_operational",
     "a running drive's heartbeat said it is not NMT operational"},
    {DriveFault::kFeedbackStale, DriveState::kDriveFeedbackStale,
     hal::kWheelFaultStatusStale | hal::kWheelFaultVelocityStale, false, "fault_feedback_stale",
     "a running drive's statusword or velocity missing beyond can.feedback_timeout_s"},
    {DriveFault::kSpeedBeyondLimit, DriveState::kWheelSpeedBeyondLimit, 0, false,
     "fault_speed_beyond_limit",
     "a measured wheel speed above vehicle.max_wheel_speed_mps + watchdog.wheel_speed_margin_mps"},
    {DriveFault::kSpeedFarFromCommand, DriveState::kWheelSpeedFarFromCommand, 0, false,
     "fault_speed_far_from_command",
     "a measured wheel speed watchdog.wheel_mismatch_mps from the command for "
     "watchdog.wheel_mismatch_s"},
}};

// Its place in kDriveFaults (and in every array indexed like it).
[[nodiscard]] constexpr std::size_t drive_fault_index(DriveFault f) noexcept {
  for (std::size_t i = 0; i < kDriveFaults.size(); ++i) {
    if (kDriveFaults[i].fault == f) return i;
  }
  return 0;
}
[[nodiscard]] constexpr const DriveFaultInfo& drive_fault_info(DriveFault f) noexcept {
  return kDriveFaults[drive_fault_index(f)];
}

struct DriveFaultParams {
  double clear_s = 0.5;            // watchdog.fault_clear_s
  int bus_off_latch_count = 3;     // watchdog.bus_off_latch_count
  double bus_off_window_s = 10.0;  // watchdog.bus_off_latch_window_s
  double max_speed_mps = 5.0;      // vehicle.max_wheel_speed_mps
  double speed_margin_mps = 0.5;   // watchdog.wheel_speed_margin_mps
  double mismatch_mps = 1.5;       // watchdog.wheel_mismatch_mps (0: off)
  double mismatch_s = 1.0;         // watchdog.wheel_mismatch_s
  [[nodiscard]] static DriveFaultParams from(const Settings& s) noexcept;
};

// One cycle's verdict: the fault that stops the robot now (kCount: none) and
// the faults that began this cycle (bit i: kDriveFaults[i]), for counting.
struct DriveFaultVerdict {
  DriveFault stop = DriveFault::kCount;
  std::uint32_t onsets = 0;
};

class DriveFaultMonitor {
 public:
  explicit DriveFaultMonitor(const DriveFaultParams& p) noexcept;

  // Once a cycle, after the wheel port's read(): what it reported and the
  // command last written (what the measured speeds should follow).
  DriveFaultVerdict observe(const hal::WheelFeedback& fb, hal::WheelPhase phase,
                            WheelSpeeds commanded, std::int64_t now_ns) noexcept;
  // Clears the latches; a cause still present latches again at the next observe().
  void rearm() noexcept;
  [[nodiscard]] bool latched() const noexcept;

 private:
  [[nodiscard]] std::uint32_t seen_now(const hal::WheelFeedback& fb, hal::WheelPhase phase,
                                       WheelSpeeds commanded, std::int64_t now_ns) noexcept;
  [[nodiscard]] bool bus_off_repeated(bool bus_off, std::int64_t now_ns) noexcept;

  DriveFaultParams p_;
  std::array<std::int64_t, kDriveFaultKinds> last_seen_ns_{};  // 0: never
  std::array<bool, kDriveFaultKinds> active_{};
  std::array<bool, kDriveFaultKinds> latched_{};
  std::array<std::int64_t, 16> bus_off_onsets_ns_{};  // ring of the latest onsets
  std::size_t bus_off_next_ = 0;
  bool bus_off_before_ = false;
  std::int64_t mismatch_since_ns_ = 0;  // 0: speeds follow the command
};

// The wheel side's state from the read stage: a fault of the monitor, else
// the driver's result and phase (only operational drives are driven).
[[nodiscard]] DriveState wheel_drive_state(hal::WheelIo io, hal::WheelPhase phase, bool up_once,
                                           DriveFault fault) noexcept;

}  // namespace ramp::app
