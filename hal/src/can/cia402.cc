#include "ramp/hal/can/cia402.hpp"

namespace ramp::hal::cia402 {

const char* to_string(DriveState s) noexcept {
  switch (s) {
    case DriveState::kNotReady:
      return "not ready to switch on";
    case DriveState::kSwitchOnDisabled:
      return "switch on disabled";
    case DriveState::kReadyToSwitchOn:
      return "ready to switch on";
    case DriveState::kSwitchedOn:
      return "switched on";
    case DriveState::kOperationEnabled:
      return "operation enabled";
    case DriveState::kQuickStop:
      return "quick stop active";
    case DriveState::kFaultReaction:
      return "fault reaction active";
    case DriveState::kFault:
      return "fault";
    case DriveState::kUnknown:
      break;
  }
  return "unknown";
}

// CiA 301 table 21 (emergency error codes), by the high nibble / byte.
const char* error_code_class(std::uint16_t code) noexcept {
  if (code == 0) return "no error";
  if (code == 0x8130) return "heartbeat or life guard lost";
  if ((code & 0xFF00) == 0xFF00) return "device specific";
  if ((code & 0xFF00) == 0x1000) return "generic";
  switch (code >> 12) {
    case 0x2:
      return "current";
    case 0x3:
      return "voltage";
    case 0x4:
      return "temperature";
    case 0x5:
      return "device hardware";
    case 0x6:
      return "device software";
    case 0x7:
      return "additional modules";
    case 0x8:
      return "monitoring";
    case 0x9:
      return "external error";
    case 0xF:
      return "additional functions";
    default:
      return "unknown";
  }
}

}  // namespace ramp::hal::cia402
