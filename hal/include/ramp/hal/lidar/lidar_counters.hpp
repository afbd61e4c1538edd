// Counters of everything that goes wrong between the wire and a scan.
// Written by the one thread that decodes; read by anyone after the fact
// (copy the struct), never reset behind the decoder's back.
#pragma once

#include <cstdint>

namespace ramp::hal {

struct LidarCounters {
  std::uint64_t packets = 0;           // data packets offered to the decoder
  std::uint64_t decoded = 0;           // accepted and turned into points
  std::uint64_t wrong_size = 0;        // payload length not the model's
  std::uint64_t wrong_source = 0;      // not in the allowlist (receiver / pcap filter)
  std::uint64_t bad_block_flag = 0;    // Velodyne block without FF EE: whole packet dropped
  std::uint64_t product_mismatch = 0;  // product byte / profile not the configured model
  std::uint64_t azimuth_gaps = 0;      // missing packets seen as an azimuth / measurement_id jump
  std::uint64_t out_of_order = 0;      // azimuth / measurement_id went backwards inside a scan
  std::uint64_t late_packets = 0;      // packets of a frame already handed out
  std::uint64_t bad_column = 0;        // Ouster column with invalid status / id out of range
  std::uint64_t points_dropped_full = 0;  // scan buffer full (should stay 0)
  std::uint64_t scans = 0;                // scans handed out
  std::uint64_t points = 0;               // points produced
  std::uint64_t position_packets = 0;     // Velodyne 8308 / Ouster IMU packets seen
  std::uint64_t position_bad = 0;         // position packets of a wrong size
};

}  // namespace ramp::hal
