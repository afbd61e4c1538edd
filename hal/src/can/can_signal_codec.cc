#include "ramp/hal/can/can_signal_codec.hpp"

#include <cmath>

namespace ramp::hal {
namespace {

// Bit positions in DBC numbering: byte = bit / 8, bit-in-byte = bit % 8.
// Intel: the signal's LSB is start_bit and it grows upwards.
// Motorola: start_bit is the MSB; it grows towards lower bits in a byte and
// continues with the next byte's bit 7.
int bit_position(const CanSignal& s, int i /* 0 = LSB */) noexcept {
  if (!s.big_endian) return s.start_bit + i;
  int pos = s.start_bit;
  for (int k = 0; k < s.length_bits - 1 - i; ++k) {
    pos = (pos % 8 == 0) ? pos + 15 : pos - 1;
  }
  return pos;
}

}  // namespace

std::int64_t signal_raw_max(const CanSignal& s) noexcept {
  return s.is_signed ? (std::int64_t{1} << (s.length_bits - 1)) - 1
                     : (std::int64_t{1} << s.length_bits) - 1;
}
std::int64_t signal_raw_min(const CanSignal& s) noexcept {
  return s.is_signed ? -(std::int64_t{1} << (s.length_bits - 1)) : 0;
}

bool signal_fits(const CanSignal& s) noexcept {
  if (s.length_bits < 1 || s.length_bits > 32 || s.start_bit < 0 || s.dlc < 1 || s.dlc > 8) {
    return false;
  }
  if (s.scale == 0.0 || !std::isfinite(s.scale) || !std::isfinite(s.offset)) return false;
  for (int i = 0; i < s.length_bits; ++i) {
    const int p = bit_position(s, i);
    if (p < 0 || p >= 8 * s.dlc) return false;
  }
  return true;
}

void pack_signal(const CanSignal& s, std::int64_t raw, std::uint8_t* data) noexcept {
  const std::uint64_t u = static_cast<std::uint64_t>(raw);
  for (int i = 0; i < s.length_bits; ++i) {
    const int p = bit_position(s, i);
    if (p < 0 || p >= 64) continue;
    const std::uint8_t mask = static_cast<std::uint8_t>(1u << (p % 8));
    if ((u >> i) & 1u)
      data[p / 8] |= mask;
    else
      data[p / 8] &= static_cast<std::uint8_t>(~mask);
  }
}

std::int64_t unpack_signal(const CanSignal& s, const std::uint8_t* data) noexcept {
  std::uint64_t u = 0;
  for (int i = 0; i < s.length_bits; ++i) {
    const int p = bit_position(s, i);
    if (p < 0 || p >= 64) continue;
    if ((data[p / 8] >> (p % 8)) & 1u) u |= std::uint64_t{1} << i;
  }
  if (s.is_signed && ((u >> (s.length_bits - 1)) & 1u)) {
    u |= ~std::uint64_t{0} << s.length_bits;  // sign-extend
  }
  return static_cast<std::int64_t>(u);
}

std::int64_t signal_raw_from_physical(const CanSignal& s, double physical, bool& clamped) noexcept {
  clamped = false;
  const double raw_f = std::nearbyint((physical - s.offset) / s.scale);
  const double hi = static_cast<double>(signal_raw_max(s)),
               lo = static_cast<double>(signal_raw_min(s));
  if (!(raw_f <= hi)) {  // also catches NaN
    clamped = true;
    return std::isnan(raw_f) ? 0 : signal_raw_max(s);
  }
  if (raw_f < lo) {
    clamped = true;
    return signal_raw_min(s);
  }
  return static_cast<std::int64_t>(raw_f);
}

double signal_physical_from_raw(const CanSignal& s, std::int64_t raw) noexcept {
  return static_cast<double>(raw) * s.scale + s.offset;
}

}  // namespace ramp::hal
