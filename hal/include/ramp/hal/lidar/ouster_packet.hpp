// Ouster lidar packet layouts (firmware 2.x): LEGACY and
// RNG19_RFL8_SIG16_NIR16. The view reads fields as the Ouster SDK exposes
// them (same widths), so its arrays can be checked against the SDK's digests.
// Fields a profile does not carry read as 0. Real-time safe, no allocation.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace ramp::hal::ouster {

enum class Profile : std::uint8_t { kLegacy, kRng19Rfl8Sig16Nir16 };

struct Layout {
  Profile profile = Profile::kLegacy;
  int pixels_per_column = 0;   // H
  int columns_per_packet = 0;  // 16
  std::size_t packet_header = 0, column_header = 0, pixel = 12, column_footer = 0,
              packet_footer = 0;
  std::size_t column_bytes() const {
    return column_header + pixels_per_column * pixel + column_footer;
  }
  std::size_t packet_bytes() const {
    return packet_header + columns_per_packet * column_bytes() + packet_footer;
  }
  static Layout make(Profile p, int pixels_per_column, int columns_per_packet) {
    Layout l;
    l.profile = p;
    l.pixels_per_column = pixels_per_column;
    l.columns_per_packet = columns_per_packet;
    if (p == Profile::kLegacy) {
      l.column_header = 16;
      l.column_footer = 4;
    } else {
      l.packet_header = 32;
      l.column_header = 12;
      l.packet_footer = 32;
    }
    return l;
  }
};

class PacketView {
 public:
  PacketView(const Layout& l, const std::uint8_t* data) : l_(l), d_(data) {}
  // Packet header (RNG19 only; 0 for LEGACY).
  std::uint16_t packet_type() const { return l_.packet_header ? u16(d_) : 0; }
  std::uint16_t packet_frame_id() const { return l_.packet_header ? u16(d_ + 2) : 0; }
  // Column header fields.
  std::uint64_t timestamp_ns(int c) const { return u64(col(c)); }
  std::uint16_t measurement_id(int c) const { return u16(col(c) + 8); }
  std::uint16_t frame_id(int c) const { return legacy() ? u16(col(c) + 10) : 0; }
  std::uint32_t encoder_count(int c) const { return legacy() ? u32(col(c) + 12) : 0; }
  std::uint32_t status(int c) const {
    return legacy() ? u32(col(c) + l_.column_header + l_.pixels_per_column * l_.pixel)
                    : u16(col(c) + 10);
  }
  // True when the column carries data (LEGACY: 0xFFFFFFFF; RNG19: bit 0).
  bool column_valid(int c) const {
    return legacy() ? status(c) == 0xFFFFFFFFu : (status(c) & 1u) != 0;
  }
  // Pixel fields of row r in column c.
  std::uint32_t range_mm(int c, int r) const {
    return u32(px(c, r)) & (legacy() ? 0x000FFFFFu : 0x0007FFFFu);
  }
  std::uint16_t reflectivity(int c, int r) const {
    return legacy() ? u16(px(c, r) + 4) : px(c, r)[4];
  }
  std::uint16_t signal(int c, int r) const { return u16(px(c, r) + 6); }
  std::uint16_t near_ir(int c, int r) const { return u16(px(c, r) + 8); }
  // LEGACY: the range word's top 4 bits; RNG19: its bits 19..23.
  std::uint8_t flags(int c, int r) const {
    return static_cast<std::uint8_t>(legacy() ? (u32(px(c, r)) >> 28) & 0x0F
                                              : (u32(px(c, r)) >> 19) & 0x1F);
  }
  std::uint32_t raw32(int c, int r, int word) const { return u32(px(c, r) + 4 * word); }

 private:
  bool legacy() const { return l_.profile == Profile::kLegacy; }
  const std::uint8_t* col(int c) const {
    return d_ + l_.packet_header + static_cast<std::size_t>(c) * l_.column_bytes();
  }
  const std::uint8_t* px(int c, int r) const {
    return col(c) + l_.column_header + static_cast<std::size_t>(r) * l_.pixel;
  }
  static std::uint16_t u16(const std::uint8_t* p) {
    std::uint16_t v;
    std::memcpy(&v, p, 2);
    return v;
  }
  static std::uint32_t u32(const std::uint8_t* p) {
    std::uint32_t v;
    std::memcpy(&v, p, 4);
    return v;
  }
  static std::uint64_t u64(const std::uint8_t* p) {
    std::uint64_t v;
    std::memcpy(&v, p, 8);
    return v;
  }
  const Layout& l_;
  const std::uint8_t* d_;
};

}  // namespace ramp::hal::ouster
