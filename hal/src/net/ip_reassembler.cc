#include "ramp/hal/net/ip_reassembler.hpp"

#include <cstring>

namespace ramp::hal {
namespace {
constexpr std::size_t kMaxIpPayload = 65535;
}

IpReassembler::IpReassembler() {
  for (auto& s : slots_) {
    s.data.resize(kMaxIpPayload + 8);
    s.have.resize((kMaxIpPayload + 8) / 8 + 1);
  }
}

const std::uint8_t* IpReassembler::add(std::uint32_t src, std::uint32_t dst, std::uint16_t id,
                                       std::uint8_t proto, std::size_t offset_bytes,
                                       bool more_fragments, const std::uint8_t* data,
                                       std::size_t size, std::size_t& out_size) noexcept {
  ++clock_;
  if (offset_bytes + size > kMaxIpPayload || (more_fragments && size % 8 != 0)) {
    ++bad_;
    return nullptr;
  }
  Slot* slot = nullptr;
  Slot* victim = &slots_[0];
  for (auto& s : slots_) {
    if (s.used && s.src == src && s.dst == dst && s.id == id && s.proto == proto) {
      slot = &s;
      break;
    }
    if (!s.used || (victim->used && s.age < victim->age)) victim = &s;
  }
  if (slot == nullptr) {
    if (victim->used) ++evicted_;
    slot = victim;
    slot->used = true;
    slot->src = src;
    slot->dst = dst;
    slot->id = id;
    slot->proto = proto;
    slot->received = slot->total = 0;
    std::memset(slot->have.data(), 0, slot->have.size());
  }
  slot->age = clock_;
  // Overlapping or repeated fragments: drop the datagram (as a defensive
  // stack does) rather than guess which copy is right.
  const std::size_t first = offset_bytes / 8, units = (size + 7) / 8;
  for (std::size_t u = first; u < first + units; ++u) {
    if (slot->have[u]) {
      ++bad_;
      slot->used = false;
      return nullptr;
    }
  }
  for (std::size_t u = first; u < first + units; ++u) slot->have[u] = 1;
  std::memcpy(slot->data.data() + offset_bytes, data, size);
  slot->received += size;
  if (!more_fragments) slot->total = offset_bytes + size;
  if (slot->total != 0 && slot->received == slot->total) {
    slot->used = false;
    ++completed_;
    out_size = slot->total;
    return slot->data.data();
  }
  return nullptr;
}

}  // namespace ramp::hal
