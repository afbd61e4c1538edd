// CAN frames as the kernel carries them (struct can_frame, 16 bytes), with
// the little codec helpers every protocol needs. Real-time safe.
#pragma once

#include <linux/can.h>

#include <cstdint>
#include <cstring>

namespace ramp::hal {

using CanFrame = struct can_frame;
static_assert(sizeof(CanFrame) == 16);

inline CanFrame make_frame(std::uint32_t id, const std::uint8_t* data, std::uint8_t len,
                           bool extended = false) noexcept {
  CanFrame f{};
  f.can_id = extended ? ((id & CAN_EFF_MASK) | CAN_EFF_FLAG) : (id & CAN_SFF_MASK);
  f.can_dlc = len > 8 ? 8 : len;
  if (data != nullptr) std::memcpy(f.data, data, f.can_dlc);
  return f;
}
inline std::uint32_t frame_id(const CanFrame& f) noexcept {
  return (f.can_id & CAN_EFF_FLAG) ? (f.can_id & CAN_EFF_MASK) : (f.can_id & CAN_SFF_MASK);
}
inline bool is_error_frame(const CanFrame& f) noexcept { return (f.can_id & CAN_ERR_FLAG) != 0; }
inline bool is_rtr(const CanFrame& f) noexcept { return (f.can_id & CAN_RTR_FLAG) != 0; }

inline void put_le(std::uint8_t* p, std::uint64_t v, int bytes) noexcept {
  for (int i = 0; i < bytes; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
inline std::uint64_t get_le(const std::uint8_t* p, int bytes) noexcept {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return v;
}

}  // namespace ramp::hal
