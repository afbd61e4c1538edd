#include "ramp/hal/can/cia402_feedback.hpp"

#include <cstring>

#include "ramp/hal/can/cia402.hpp"

namespace ramp::hal {

Cia402Layout Cia402Layout::from(const CanParams& p) noexcept {
  Cia402Layout l;
  l.node_ids = {static_cast<std::uint8_t>(p.left_node_id),
                static_cast<std::uint8_t>(p.right_node_id)};
  l.status_base = static_cast<std::uint32_t>(p.tpdo_status_base);
  l.velocity_base = static_cast<std::uint32_t>(p.tpdo_velocity_base);
  l.velocity_offset_B = p.tpdo_velocity_offset_B;
  return l;
}

Cia402Message decode_cia402_frame(const CanFrame& f, const Cia402Layout& layout) noexcept {
  Cia402Message m;
  // CANopen uses 11-bit identifiers only: an extended frame is someone else's.
  if ((f.can_id & (CAN_EFF_FLAG | CAN_ERR_FLAG)) != 0) return m;
  const std::uint32_t id = frame_id(f);
  const int dlc = f.can_dlc > 8 ? 8 : f.can_dlc;
  for (int w = 0; w < 2; ++w) {
    const std::uint32_t node = layout.node_ids[static_cast<std::size_t>(w)];
    const bool hb = id == cia402::kHeartbeatBase + node;
    const bool emcy = id == cia402::kEmcyBase + node;
    const bool sdo = id == cia402::kSdoTxBase + node;
    const bool status = id == layout.status_base + node;
    const bool velocity = id == layout.velocity_base + node;
    if (!(hb || emcy || sdo || status || velocity)) continue;
    m.wheel = w;
    const int velocity_end = layout.velocity_offset_B + 4;
    const bool short_frame = (hb && dlc < 1) || (emcy && dlc < 8) || (sdo && dlc < 8) ||
                             (status && dlc < 2) || (velocity && dlc < velocity_end);
    if (is_rtr(f) || short_frame) {
      m.parts = Cia402Message::kMalformed;
      return m;
    }
    if (hb) {
      m.parts |= Cia402Message::kHeartbeat;
      m.nmt_state = f.data[0];
    }
    if (emcy) {
      wire::Emcy e;
      std::memcpy(&e, f.data, sizeof e);
      m.parts |= Cia402Message::kEmergency;
      m.error_code = e.error_code;
      m.error_register = e.error_register;
    }
    if (sdo) {
      std::memcpy(&m.sdo, f.data, sizeof m.sdo);
      m.parts |= Cia402Message::kSdoAnswer;
    }
    if (status) {
      m.parts |= Cia402Message::kStatusword;
      m.statusword = static_cast<std::uint16_t>(get_le(f.data, 2));
    }
    if (velocity) {  // may share the statusword's TPDO
      m.parts |= Cia402Message::kVelocity;
      m.velocity_counts = static_cast<std::int32_t>(
          static_cast<std::uint32_t>(get_le(f.data + layout.velocity_offset_B, 4)));
    }
    return m;
  }
  return m;
}

}  // namespace ramp::hal
