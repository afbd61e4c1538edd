// What the drives report back (ros2_control's read() side): per drive the
// CiA 402 state, fault code, NMT state, measured wheel velocity and how fresh
// each is; plus the driver's own phase. Plain data, filled by
// WheelCommandSink::read() on the control thread.
#pragma once

#include <array>
#include <cstdint>

#include "ramp/hal/can/cia402.hpp"

namespace ramp::hal {

// The driver's own state machine (PX4 driver style).
enum class WheelPhase : std::uint8_t {
  kInactive,     // configured, not activated: drives held disabled
  kBringUp,      // NMT start, SDO configuration, controlword sequence
  kOperational,  // commands reach the drives
  kFault,        // a drive faulted (cleared per the fault-reset policy) or refused
                 // its commissioning (held until it reboots)
  kRecovering,   // link dead (closed, sends failing, every drive silent): retry after back-off
};
const char* to_string(WheelPhase p) noexcept;

// Run-time faults the driver saw on the bus since the last read(), one bit
// each (WheelFeedback::faults). The driver reports them; the control cycle
// decides what stops, for how long and what latches (app/runtime/drive_faults.hpp).
enum WheelFault : std::uint16_t {
  kWheelFaultNone = 0,
  kWheelFaultBusOff = 1 << 0,             // the controller reported bus-off
  kWheelFaultSendRefused = 1 << 1,        // the transport refused a frame
  kWheelFaultStatusStale = 1 << 2,        // operational, no statusword within feedback_timeout_s
  kWheelFaultVelocityStale = 1 << 3,      // operational, no velocity within feedback_timeout_s
  kWheelFaultForeignMaster = 1 << 4,      // a heartbeat on ramp's own COB-ID (0x700 + master id)
  kWheelFaultNmtNotOperational = 1 << 5,  // a running drive's heartbeat says not operational
};

// Why a drive was not enabled at bring-up: an object of its commissioning
// (cia402_commissioning.hpp) refused with an SDO abort, read back different
// from what was written, or not readable as an expedited value.
struct CommissioningFault {
  enum class Kind : std::uint8_t { kNone, kRefused, kMismatch, kUnreadable };
  Kind kind = Kind::kNone;
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::uint32_t abort_code = 0;  // kRefused
  std::uint32_t wrote = 0;       // kMismatch
  std::uint32_t read = 0;
};

struct DriveFeedback {
  cia402::DriveState state = cia402::DriveState::kUnknown;  // from statusword 0x6041
  std::uint16_t statusword = 0;
  std::uint16_t error_code = 0;  // last emergency / 0x603F (0: none)
  std::uint8_t error_register = 0;
  std::uint8_t nmt_state = 0;      // last heartbeat byte (0x05 operational)
  double velocity_mps = 0.0;       // measured (0x606C), wheel frame (inversion undone)
  double velocity_stamp_s = -1.0;  // when it arrived (-1: never)
  double status_stamp_s = -1.0;    // when the last statusword arrived (-1: never)
  double heartbeat_stamp_s = -1.0;
  bool velocity_fresh = false;       // younger than feedback_timeout_s
  bool heartbeat_fresh = false;      // younger than heartbeat_timeout_s
  CommissioningFault commissioning;  // kind kNone: commissioned (or still being)
};

struct WheelFeedback {
  WheelPhase phase = WheelPhase::kInactive;
  std::array<DriveFeedback, 2> drives;     // 0 left, 1 right
  int faulted_drive = -1;                  // first drive in fault (-1: none)
  std::uint16_t faults = kWheelFaultNone;  // WheelFault bits seen since the last read()
  double stamp_s = 0.0;                    // now_s of the read()
  [[nodiscard]] bool velocity_fresh() const noexcept {
    return drives[0].velocity_fresh && drives[1].velocity_fresh;
  }
  [[nodiscard]] double left_mps() const noexcept { return drives[0].velocity_mps; }
  [[nodiscard]] double right_mps() const noexcept { return drives[1].velocity_mps; }
};

}  // namespace ramp::hal
