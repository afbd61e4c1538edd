// Velodyne VLP-16 / VLP-32C / HDL-32E data and position packet decoder.
//
// Construct while configuring (may throw, allocates the scan buffers once);
// decode() is noexcept, allocation-free and meant for the receiving thread.
// Points come out in the REP-103 sensor frame (x forward, y left, z up),
// each with the time since the start of its scan taken from the manual's
// firing tables and the packet's top-of-hour timestamp.
// Scans are cut where the firing azimuth crosses cut_angle_deg (the drivers'
// cut_angle / scan_phase); slices are handed out every slice_deg of azimuth.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "ramp/hal/lidar/decode_status.hpp"
#include "ramp/hal/lidar/lidar_counters.hpp"
#include "ramp/hal/lidar/lidar_params.hpp"
#include "ramp/hal/lidar/scan_assembler.hpp"
#include "ramp/hal/lidar/velodyne_calibration.hpp"

namespace ramp::hal {
namespace velodyne {
struct DataPacket;
}

// What a position packet (port 8308) says.
struct VelodynePosition {
  std::uint32_t top_of_hour_us = 0;
  std::uint8_t pps_status = 0;  // 0 absent, 1 synchronising, 2 locked, 3 error
  char nmea[129] = {};          // NUL-terminated sentence ($GPRMC...)
};

class VelodyneDecoder {
 public:
  // Throws std::invalid_argument for a non-Velodyne model or a calibration
  // whose laser count does not match the model.
  VelodyneDecoder(const LidarParams& params, VelodyneCalibration calibration);

  // One UDP payload from the data port. stamp_s: host receive time of the packet.
  DecodeStatus decode(const std::uint8_t* data, std::size_t size, double stamp_s) noexcept;
  // One UDP payload from the position port; false (counted) if malformed.
  bool decode_position(const std::uint8_t* data, std::size_t size, VelodynePosition& out) noexcept;
  // Closes the open scan as incomplete (end of a recording).
  void flush() noexcept;

  ScanAssembler& assembler() noexcept { return assembler_; }
  const LidarCounters& counters() const noexcept { return counters_; }
  LidarModel model() const noexcept { return model_; }
  // Last return-mode byte seen (0x37 strongest, 0x38 last, 0x39 dual).
  std::uint8_t return_mode() const noexcept { return return_mode_; }

 private:
  struct Laser {
    float cos_vert, sin_vert, cos_rot, sin_rot;
    float dist_corr_m, vert_off_m, horiz_off_m;
    std::uint16_t ring;
  };
  // Where decode() writes the open scan's points, and what it counted.
  struct PointCursor {
    core::LidarPoint* out;
    std::size_t n, cap;
    std::uint64_t dropped, produced;
  };
  // One firing of a block group: its first block, index in the block, the
  // group's azimuth and step, and its times.
  struct Firing {
    int b, f, az, diff;
    double group_us, group_start_us;
  };
  // The stages of decode(), in order (velodyne_decoder.cc says why each).
  DecodeStatus check_packet(const std::uint8_t* data, std::size_t size,
                            velodyne::DataPacket& pkt) noexcept;
  bool late_packet(const velodyne::DataPacket& pkt) noexcept;
  int group_step(const velodyne::DataPacket& pkt, int g, int groups, int stride) noexcept;
  void cut_and_slice(int fa, std::uint32_t toh_us, double firing_us, double stamp_s,
                     PointCursor& cur) noexcept;
  // Inlined into decode(): the points loop keeps the cursor in registers.
  [[gnu::always_inline]] void emit_firing(const velodyne::DataPacket& pkt, const Firing& fr,
                                          bool dual, int stride, std::uint32_t toh_us,
                                          PointCursor& cur) noexcept;
  void open_scan(std::uint32_t toh_us, double offset_us, double stamp_s) noexcept;
  // A silence (sensor dropout, cable, switch) ends the open scan, so no scan
  // or slice spans it.
  void end_scan_at_silence(std::uint32_t toh_us) noexcept;
  void close_scan() noexcept;

  LidarModel model_;
  std::uint8_t product_;
  int lasers_per_firing_;  // 16 VLP-16 (two firings a block), else 32
  float distance_unit_m_;
  double firing_period_us_;  // one firing sequence of all lasers
  double laser_spacing_us_;  // between consecutive lasers (pairs on VLP-32C)
  bool paired_firing_;       // VLP-32C fires lasers 2k and 2k+1 together
  std::array<Laser, 32> lasers_{};
  int cut_cdeg_;
  int slice_cdeg_;
  float min_range_m_, max_range_m_;
  bool check_product_;

  ScanAssembler assembler_;
  LidarCounters counters_;
  std::uint8_t return_mode_ = 0;

  // Scan state.
  bool scan_open_ = false;
  std::uint32_t scan_toh_us_ = 0;
  double scan_offset_us_ = 0.0;
  double scan_start_s_ = 0.0;
  int prev_rel_cdeg_ = -1;  // azimuth relative to the cut of the last firing
  int prev_slice_ = -1;
  double coverage_cdeg_ = 0.0;
  int last_block_az_ = -1;  // azimuth of the previous packet's last block
  int last_diff_cdeg_ = 0;  // last plausible azimuth step between block groups
  std::uint32_t last_toh_us_ = 0;
  bool have_last_toh_ = false;
};

}  // namespace ramp::hal
