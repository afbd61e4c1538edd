// IPv4 fragment reassembly for captures (Ouster 128-beam packets are
// 24,832 B and arrive in ~17 fragments). Fixed number of slots, each with a
// 64 KiB buffer, allocated at construction; an incomplete datagram is evicted
// (counted) when its slot is needed. Thread: one reader.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace ramp::hal {

class IpReassembler {
 public:
  static constexpr int kSlots = 8;
  IpReassembler();

  // Feeds one fragment (IP payload bytes at byte offset `offset_bytes`).
  // Returns a pointer to the whole IP payload (and its size) once complete,
  // else nullptr. The pointer is valid until the next add().
  const std::uint8_t* add(std::uint32_t src, std::uint32_t dst, std::uint16_t id,
                          std::uint8_t proto, std::size_t offset_bytes, bool more_fragments,
                          const std::uint8_t* data, std::size_t size,
                          std::size_t& out_size) noexcept;

  std::uint64_t evicted() const noexcept { return evicted_; }
  std::uint64_t bad() const noexcept { return bad_; }
  std::uint64_t completed() const noexcept { return completed_; }

 private:
  struct Slot {
    bool used = false;
    std::uint32_t src = 0, dst = 0;
    std::uint16_t id = 0;
    std::uint8_t proto = 0;
    std::size_t received = 0;  // bytes (fragments do not overlap in practice; overlaps drop)
    std::size_t total = 0;     // known once the last fragment arrived
    std::uint64_t age = 0;
    std::vector<std::uint8_t> data;
    std::vector<std::uint8_t> have;  // one flag per 8-byte unit
  };
  std::array<Slot, kSlots> slots_;
  std::uint64_t clock_ = 0, evicted_ = 0, bad_ = 0, completed_ = 0;
};

}  // namespace ramp::hal
