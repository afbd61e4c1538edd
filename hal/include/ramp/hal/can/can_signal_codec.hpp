// DBC-style signal packing (Intel and Motorola byte order, DBC bit
// numbering). Real-time safe. Raw values are clamped to the signal's range.
#pragma once

#include <cstdint>

#include "ramp/hal/can/can_params.hpp"

namespace ramp::hal {

// Largest / smallest raw value the signal can carry.
std::int64_t signal_raw_max(const CanSignal& s) noexcept;
std::int64_t signal_raw_min(const CanSignal& s) noexcept;
// Writes raw (already in range) into data[0..7]; other bits untouched.
void pack_signal(const CanSignal& s, std::int64_t raw, std::uint8_t* data) noexcept;
std::int64_t unpack_signal(const CanSignal& s, const std::uint8_t* data) noexcept;
// Physical value <-> raw: raw = round((physical - offset) / scale), clamped.
// `clamped` is set when the value did not fit.
std::int64_t signal_raw_from_physical(const CanSignal& s, double physical, bool& clamped) noexcept;
double signal_physical_from_raw(const CanSignal& s, std::int64_t raw) noexcept;
// True if the layout fits in dlc bytes (checked while configuring).
bool signal_fits(const CanSignal& s) noexcept;

}  // namespace ramp::hal
