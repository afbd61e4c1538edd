// Decoding what the drives send (CiA 301 / 402): heartbeat (0x700+node),
// emergency (0x80+node), statusword and velocity actual value TPDOs (COB-IDs
// from config), SDO answers (0x580+node). Pure and noexcept: the driver and
// the fuzzer call it on every received frame; a frame that is for one of our
// drives but too short (or a remote request) is kMalformed, never trusted.
#pragma once

#include <array>
#include <bit>
#include <cstdint>

#include "ramp/hal/can/can_frame.hpp"
#include "ramp/hal/can/can_params.hpp"

namespace ramp::hal {

namespace wire {
static_assert(std::endian::native == std::endian::little, "CANopen is little-endian on the wire");
// Emergency object (CiA 301 7.2.7.3).
struct [[gnu::packed]] Emcy {
  std::uint16_t error_code;
  std::uint8_t error_register;  // 0x1001
  std::uint8_t vendor[5];
};
static_assert(sizeof(Emcy) == 8);
// Expedited SDO (request and answer share the layout).
struct [[gnu::packed]] Sdo {
  std::uint8_t command;
  std::uint16_t index;
  std::uint8_t sub;
  std::uint32_t data;
};
static_assert(sizeof(Sdo) == 8);
}  // namespace wire

// Which COB-IDs carry feedback, from CanParams.
struct Cia402Layout {
  std::array<std::uint8_t, 2> node_ids{1, 2};  // left, right
  std::uint32_t status_base = 0x180;
  std::uint32_t velocity_base = 0x280;
  int velocity_offset_B = 0;
  static Cia402Layout from(const CanParams& p) noexcept;
};

struct Cia402Message {
  enum Part : std::uint8_t {
    kHeartbeat = 1,
    kStatusword = 2,
    kVelocity = 4,
    kEmergency = 8,
    kSdoAnswer = 16,
    kMalformed = 32,  // addressed like ours, but too short / remote request
  };
  std::uint8_t parts = 0;  // none: not from our drives
  int wheel = -1;          // 0 left, 1 right
  std::uint8_t nmt_state = 0;
  std::uint16_t statusword = 0;
  std::int32_t velocity_counts = 0;
  std::uint16_t error_code = 0;
  std::uint8_t error_register = 0;
  wire::Sdo sdo{};
};

Cia402Message decode_cia402_frame(const CanFrame& f, const Cia402Layout& layout) noexcept;

}  // namespace ramp::hal
