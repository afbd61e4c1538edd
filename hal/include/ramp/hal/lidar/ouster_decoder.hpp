// Ouster OS lidar packet decoder (LEGACY and RNG19_RFL8_SIG16_NIR16).
//
// Construct while configuring (throws on a bad layout; allocates the
// per-pixel direction table and the scan buffers once). decode() is noexcept
// and allocation-free. Columns are placed by measurement_id; a frame closes
// when its column window is full or when frame_id changes (then marked
// incomplete) or at a silence of more than 100 ms in the column clock;
// packets of a frame already handed out are late and dropped.
// Slices are marked every slice_deg of columns.
// Points: the SDK's xyz model (beam angles, lidar_origin_to_beam_origin,
// lidar_to_sensor_transform) in the sensor frame; time from column stamps.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "ramp/hal/lidar/decode_status.hpp"
#include "ramp/hal/lidar/lidar_counters.hpp"
#include "ramp/hal/lidar/lidar_params.hpp"
#include "ramp/hal/lidar/ouster_metadata.hpp"
#include "ramp/hal/lidar/ouster_packet.hpp"
#include "ramp/hal/lidar/scan_assembler.hpp"

namespace ramp::hal {

class OusterDecoder {
 public:
  OusterDecoder(const LidarParams& params, OusterMetadata metadata);

  DecodeStatus decode(const std::uint8_t* data, std::size_t size, double stamp_s) noexcept;
  void flush() noexcept;

  ScanAssembler& assembler() noexcept { return assembler_; }
  const LidarCounters& counters() const noexcept { return counters_; }
  const ouster::Layout& layout() const noexcept { return layout_; }
  const OusterMetadata& metadata() const noexcept { return meta_; }
  // Frame id of the scan last handed out, and its column count.
  int last_frame_id() const noexcept { return last_closed_frame_; }
  int last_frame_columns() const noexcept { return last_closed_columns_; }

 private:
  void close_frame(bool complete) noexcept;
  // A jump in the column clock of more than a turn ends the open frame.
  void end_frame_at_silence(const ouster::PacketView& v) noexcept;

  OusterMetadata meta_;
  ouster::Layout layout_;
  int width_, height_, window_columns_;
  float min_range_m_, max_range_m_;
  bool check_product_;
  double slice_deg_;
  // Per column m and row r: unit direction and offset (sensor frame, m).
  std::vector<float> dir_, off_;
  std::vector<std::uint8_t> seen_;  // column seen in the open frame
  ScanAssembler assembler_;
  LidarCounters counters_;
  int frame_id_ = -1, last_closed_frame_ = -1, last_closed_columns_ = 0;
  int columns_ = 0, last_mid_ = -1, last_slice_ = 0;
  std::uint64_t frame_t0_ns_ = 0;
  std::uint64_t last_ts_ns_ = 0;  // stamp of the last column placed
  double frame_start_s_ = 0.0;
};

}  // namespace ramp::hal
