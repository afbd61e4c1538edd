// CANopen CiA 301 / 402 constants shared by the driver, the feedback decoder
// and the fake drive.
#pragma once

#include <cstdint>

namespace ramp::hal::cia402 {

inline constexpr std::uint32_t kNmtId = 0x000;
inline constexpr std::uint8_t kNmtStart = 0x01;
inline constexpr std::uint32_t kEmcyBase = 0x080;   // emergency (error code) from the drive
inline constexpr std::uint32_t kTpdo1Base = 0x180;  // statusword from the drive
inline constexpr std::uint32_t kRpdo1Base = 0x200;  // controlword + target velocity to the drive
inline constexpr std::uint32_t kSdoTxBase = 0x580;  // drive -> host
inline constexpr std::uint32_t kSdoRxBase = 0x600;  // host -> drive
inline constexpr std::uint32_t kHeartbeatBase = 0x700;
inline constexpr std::uint32_t kTpdo2Base = 0x280;  // velocity actual value (usual mapping)

// Heartbeat payload: the producer's NMT state.
inline constexpr std::uint8_t kNmtBootUp = 0x00, kNmtStopped = 0x04, kNmtOperational = 0x05,
                              kNmtPreOperational = 0x7F;

inline constexpr std::uint16_t kConsumerHeartbeatTime = 0x1016;  // sub n: u32 (node << 16) | ms
inline constexpr std::uint16_t kProducerHeartbeatTime = 0x1017;  // u16 ms
inline constexpr std::uint16_t kErrorCode = 0x603F;              // u16, last fault
inline constexpr std::uint16_t kAbortConnectionOption = 0x6007;  // i16
inline constexpr std::uint16_t kVelocityActual = 0x606C;         // i32
inline constexpr std::uint16_t kControlword = 0x6040;
inline constexpr std::uint16_t kStatusword = 0x6041;
inline constexpr std::uint16_t kModesOfOperation = 0x6060;
inline constexpr std::uint16_t kQuickStopOption = 0x605A;  // i16
inline constexpr std::uint16_t kShutdownOption = 0x605B;   // i16
inline constexpr std::uint16_t kProfileDecel = 0x6084;     // u32, velocity units / s
inline constexpr std::uint16_t kQuickStopDecel = 0x6085;   // u32, velocity units / s
inline constexpr std::uint16_t kTargetVelocity = 0x60FF;

// Expedited SDO download command specifiers (1, 2, 4 data bytes) and answers.
inline constexpr std::uint8_t kSdoWrite1 = 0x2F, kSdoWrite2 = 0x2B, kSdoWrite4 = 0x23;
inline constexpr std::uint8_t kSdoWriteAck = 0x60, kSdoAbort = 0x80;
inline constexpr std::uint8_t sdo_write_command(int bytes) noexcept {
  return bytes == 1 ? kSdoWrite1 : bytes == 2 ? kSdoWrite2 : kSdoWrite4;
}
// The low `bytes` bytes of an SDO's data field.
inline constexpr std::uint32_t sdo_value_mask(int bytes) noexcept {
  return bytes >= 4 ? 0xFFFFFFFFu : (1u << (8 * bytes)) - 1u;
}
// Expedited SDO upload: the request, and the answer's specifier bits (0x40
// upload, e = 0x02 expedited, s = 0x01 size indicated, n in bits 2-3 the
// bytes that carry no data).
inline constexpr std::uint8_t kSdoRead = 0x40, kSdoReadAnswerMask = 0xE0, kSdoReadAnswer = 0x40;
inline constexpr std::uint8_t kSdoReadExpedited = 0x02, kSdoReadSizeIndicated = 0x01;
inline constexpr std::uint8_t sdo_read_answer(int bytes) noexcept {
  return static_cast<std::uint8_t>(0x43 | ((4 - bytes) << 2));
}
// SDO abort codes (CiA 301 table 22).
inline constexpr std::uint32_t kAbortNoObject = 0x06020000;
inline constexpr std::uint32_t kAbortValueRange = 0x06090030;

inline constexpr std::uint16_t kCwShutdown = 0x0006, kCwSwitchOn = 0x0007,
                               kCwEnableOperation = 0x000F, kCwFaultReset = 0x0080;

// Statusword decoding (CiA 402 table 30).
enum class DriveState : std::uint8_t {
  kNotReady,
  kSwitchOnDisabled,
  kReadyToSwitchOn,
  kSwitchedOn,
  kOperationEnabled,
  kQuickStop,
  kFaultReaction,
  kFault,
  kUnknown
};
inline DriveState decode_statusword(std::uint16_t sw) noexcept {
  if ((sw & 0x4F) == 0x00) return DriveState::kNotReady;
  if ((sw & 0x4F) == 0x40) return DriveState::kSwitchOnDisabled;
  if ((sw & 0x6F) == 0x21) return DriveState::kReadyToSwitchOn;
  if ((sw & 0x6F) == 0x23) return DriveState::kSwitchedOn;
  if ((sw & 0x6F) == 0x27) return DriveState::kOperationEnabled;
  if ((sw & 0x6F) == 0x07) return DriveState::kQuickStop;
  if ((sw & 0x4F) == 0x0F) return DriveState::kFaultReaction;
  if ((sw & 0x4F) == 0x08) return DriveState::kFault;
  return DriveState::kUnknown;
}
inline std::uint16_t statusword_of(DriveState s) noexcept {
  switch (s) {
    case DriveState::kSwitchOnDisabled:
      return 0x0240;
    case DriveState::kReadyToSwitchOn:
      return 0x0221;
    case DriveState::kSwitchedOn:
      return 0x0223;
    case DriveState::kOperationEnabled:
      return 0x0227;
    case DriveState::kQuickStop:
      return 0x0207;
    case DriveState::kFaultReaction:
      return 0x020F;
    case DriveState::kFault:
      return 0x0208;
    default:
      return 0x0200;
  }
}

const char* to_string(DriveState s) noexcept;
// The CiA 301 class of an emergency / 0x603F error code ("current",
// "voltage", "temperature", ...), for the status line.
const char* error_code_class(std::uint16_t code) noexcept;

}  // namespace ramp::hal::cia402
