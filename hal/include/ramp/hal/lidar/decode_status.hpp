// What a decoder did with one packet. Real-time safe value type.
#pragma once

#include <cstdint>

namespace ramp::hal {

enum class DecodeStatus : std::uint8_t {
  kOk,               // points added (check the assembler for a finished slice / scan)
  kWrongSize,        // dropped: length is not the model's packet length
  kBadBlockFlag,     // dropped: a Velodyne block without FF EE
  kProductMismatch,  // dropped: product byte / profile is not the configured model
  kLate,             // dropped: belongs to a frame already handed out
  kBadColumn,        // some columns dropped (Ouster): id out of range / invalid
};

const char* to_string(DecodeStatus s) noexcept;

}  // namespace ramp::hal
