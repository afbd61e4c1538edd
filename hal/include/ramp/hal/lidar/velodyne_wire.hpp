// Velodyne wire layouts (VLP-16, VLP-32C, HDL-32E), as in the user manuals
// and ../shared/FIELD-NOTES.md. All little-endian; read through memcpy-free
// packed structs, which is fine on x86-64 and aarch64 (unaligned loads).
#pragma once

#include <cstddef>
#include <cstdint>

namespace ramp::hal::velodyne {

inline constexpr std::size_t kDataPacketBytes = 1206;
inline constexpr std::size_t kPositionPacketBytes = 512;
inline constexpr int kBlocksPerPacket = 12;
inline constexpr int kChannelsPerBlock = 32;
inline constexpr std::uint16_t kBlockFlag = 0xEEFF;  // bytes FF EE read little-endian

inline constexpr std::uint8_t kReturnStrongest = 0x37;
inline constexpr std::uint8_t kReturnLast = 0x38;
inline constexpr std::uint8_t kReturnDual = 0x39;
inline constexpr std::uint8_t kProductHdl32e = 0x21;
inline constexpr std::uint8_t kProductVlp16 = 0x22;
inline constexpr std::uint8_t kProductVlp32c = 0x28;

#pragma pack(push, 1)
struct Channel {
  std::uint16_t distance;  // units of 2 mm (4 mm on VLP-32C)
  std::uint8_t reflectivity;
};
struct Block {
  std::uint16_t flag;          // kBlockFlag
  std::uint16_t azimuth_cdeg;  // 0..35999
  Channel channels[kChannelsPerBlock];
};
struct DataPacket {
  Block blocks[kBlocksPerPacket];
  std::uint32_t top_of_hour_us;  // time of the first firing of block 0
  std::uint8_t return_mode;
  std::uint8_t product;
};
struct PositionPacket {
  std::uint8_t unused0[198];
  std::uint32_t top_of_hour_us;
  std::uint8_t pps_status;  // 0 absent, 1 synchronising, 2 locked, 3 error
  std::uint8_t unused1[3];
  char nmea[128];  // $GPRMC / $GPGGA sentence, NUL padded
  std::uint8_t unused2[178];
};
#pragma pack(pop)
static_assert(sizeof(Channel) == 3);
static_assert(sizeof(Block) == 100);
static_assert(sizeof(DataPacket) == kDataPacketBytes);
static_assert(sizeof(PositionPacket) == kPositionPacketBytes);

}  // namespace ramp::hal::velodyne
