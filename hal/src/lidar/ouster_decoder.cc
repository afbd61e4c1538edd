#include "ramp/hal/lidar/ouster_decoder.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>

namespace ramp::hal {

OusterDecoder::OusterDecoder(const LidarParams& params, OusterMetadata metadata)
    : meta_(std::move(metadata)),
      layout_(
          ouster::Layout::make(meta_.profile, meta_.pixels_per_column, meta_.columns_per_packet)),
      width_(meta_.columns_per_frame),
      height_(meta_.pixels_per_column),
      window_columns_(meta_.column_last - meta_.column_first + 1),
      min_range_m_(static_cast<float>(params.min_range_m)),
      max_range_m_(static_cast<float>(params.max_range_m)),
      check_product_(params.check_product_byte),
      slice_deg_(params.slice_deg > 0 ? params.slice_deg : 360.0),
      dir_(static_cast<std::size_t>(width_) * height_ * 3),
      off_(static_cast<std::size_t>(width_) * height_ * 3),
      seen_(static_cast<std::size_t>(width_)),
      assembler_(static_cast<std::size_t>(width_) * height_) {
  if (params.model != LidarModel::kOuster) {
    throw std::invalid_argument("OusterDecoder: model is not ouster");
  }
  // The SDK's xyz model: beam i at column m looks along encoder angle
  // 2*pi*(1 - m/W) plus the beam's own azimuth, from a beam origin n mm out
  // from the lidar axis; then lidar -> sensor frame.
  const double n_mm = meta_.lidar_origin_to_beam_origin_mm;
  const auto& T = meta_.lidar_to_sensor;
  for (int m = 0; m < width_; ++m) {
    const double enc = 2.0 * std::numbers::pi * (1.0 - static_cast<double>(m) / width_);
    for (int r = 0; r < height_; ++r) {
      const double az = -meta_.beam_azimuth_deg[r] * std::numbers::pi / 180.0;
      const double alt = meta_.beam_altitude_deg[r] * std::numbers::pi / 180.0;
      const double d[3] = {std::cos(enc + az) * std::cos(alt), std::sin(enc + az) * std::cos(alt),
                           std::sin(alt)};
      const double o[3] = {std::cos(enc) * n_mm - d[0] * n_mm, std::sin(enc) * n_mm - d[1] * n_mm,
                           -d[2] * n_mm};
      const std::size_t k = (static_cast<std::size_t>(m) * height_ + r) * 3;
      for (int a = 0; a < 3; ++a) {
        dir_[k + a] =
            static_cast<float>(T[a * 4 + 0] * d[0] + T[a * 4 + 1] * d[1] + T[a * 4 + 2] * d[2]);
        off_[k + a] = static_cast<float>(
            (T[a * 4 + 0] * o[0] + T[a * 4 + 1] * o[1] + T[a * 4 + 2] * o[2] + T[a * 4 + 3]) *
            1e-3);
      }
    }
  }
}

void OusterDecoder::close_frame(bool complete) noexcept {
  assembler_.mark_slice();
  assembler_.close(frame_start_s_, 360.0 * columns_ / width_, complete);
  ++counters_.scans;
  last_closed_frame_ = frame_id_;
  last_closed_columns_ = columns_;
  frame_id_ = -1;
  columns_ = 0;
  last_mid_ = -1;
  last_slice_ = 0;
  std::fill(seen_.begin(), seen_.end(), 0);
}

// Columns come every 49-98 us (1024/2048 x 10/20 Hz) by the sensor's own
// clock; a jump of more than a 10 Hz turn (100 ms) is a silence (dropout,
// cable, switch). The frame id usually changes across one and closes the open
// frame anyway, but that frame is then handed out incomplete and, after a
// silence inside one frame id (a restart, a wrapped 16-bit id), the columns
// after it would join points seen from wherever the robot has got to. Ending
// the frame here makes both cases one and counts it, as the Velodyne decoder
// does (tests/hal ASilenceEndsTheOpenFrame).
void OusterDecoder::end_frame_at_silence(const ouster::PacketView& v) noexcept {
  constexpr std::uint64_t kSilenceNs = kSensorSilenceUs * 1000u;
  for (int c = 0; c < layout_.columns_per_packet; ++c) {
    if (!v.column_valid(c)) continue;
    const std::uint64_t ts = v.timestamp_ns(c);
    if (last_ts_ns_ != 0 && ts > last_ts_ns_ + kSilenceNs) {
      ++counters_.silences;
      flush();
      last_closed_frame_ = -1;  // the same frame id after a silence is new, not late
    }
    return;
  }
}

void OusterDecoder::flush() noexcept {
  if (frame_id_ >= 0 && columns_ > 0) close_frame(columns_ == window_columns_);
}

DecodeStatus OusterDecoder::decode(const std::uint8_t* data, std::size_t size,
                                   double stamp_s) noexcept {
  ++counters_.packets;
  if (data == nullptr || size != layout_.packet_bytes()) {
    // A packet of the other profile (or another beam count) is a
    // configuration error, not line noise: say so.
    ++counters_.wrong_size;
    return DecodeStatus::kWrongSize;
  }
  const ouster::PacketView v(layout_, data);
  if (layout_.profile != ouster::Profile::kLegacy && v.packet_type() != 1) {
    ++counters_.product_mismatch;
    if (check_product_) return DecodeStatus::kProductMismatch;
  }
  end_frame_at_silence(v);
  const int fid = layout_.profile == ouster::Profile::kLegacy ? v.frame_id(0) : v.packet_frame_id();
  if (fid == last_closed_frame_) {
    ++counters_.late_packets;
    return DecodeStatus::kLate;
  }
  if (frame_id_ >= 0 && fid != frame_id_) close_frame(columns_ == window_columns_);
  DecodeStatus status = DecodeStatus::kOk;
  core::LidarPoint* out = assembler_.open_data();
  std::size_t n = assembler_.open_count();
  const std::size_t cap = assembler_.capacity();
  for (int c = 0; c < layout_.columns_per_packet; ++c) {
    const int mid = v.measurement_id(c);
    if (!v.column_valid(c) || mid >= width_ || mid < meta_.column_first ||
        mid > meta_.column_last || seen_[mid]) {
      ++counters_.bad_column;
      status = DecodeStatus::kBadColumn;
      continue;
    }
    if (frame_id_ < 0) {
      frame_id_ = fid;
      frame_t0_ns_ = v.timestamp_ns(c);
      frame_start_s_ = stamp_s;
      assembler_.set_open_start_s(stamp_s);
    }
    if (last_mid_ >= 0) {
      if (mid <= last_mid_) {
        ++counters_.out_of_order;
      } else if (c == 0 && mid != last_mid_ + 1) {
        ++counters_.azimuth_gaps;
      }
    }
    last_mid_ = mid;
    seen_[mid] = 1;
    ++columns_;
    const std::uint64_t ts = v.timestamp_ns(c);
    last_ts_ns_ = ts;
    const float time_s = ts > frame_t0_ns_ ? static_cast<float>((ts - frame_t0_ns_) * 1e-9) : 0.0f;
    const float* d = &dir_[static_cast<std::size_t>(mid) * height_ * 3];
    const float* o = &off_[static_cast<std::size_t>(mid) * height_ * 3];
    for (int r = 0; r < height_; ++r, d += 3, o += 3) {
      const std::uint32_t mm = v.range_mm(c, r);
      if (mm == 0) continue;
      const float range_m = mm * 1e-3f;
      if (range_m < min_range_m_ || range_m > max_range_m_) continue;
      if (n >= cap) {
        ++counters_.points_dropped_full;
        continue;
      }
      core::LidarPoint& p = out[n++];
      p.x_m = range_m * d[0] + o[0];
      p.y_m = range_m * d[1] + o[1];
      p.z_m = range_m * d[2] + o[2];
      p.intensity = v.reflectivity(c, r);
      p.time_s = time_s;
      p.ring = static_cast<std::uint16_t>(height_ - 1 - r);  // beam 0 is the top one
      p.return_index = 0;
      p.reserved = 0;
    }
  }
  counters_.points += n - assembler_.open_count();
  assembler_.set_open_count(n);
  ++counters_.decoded;
  // Partial scans every slice_deg of columns (by measurement_id).
  if (last_mid_ >= 0) {
    const int slice = static_cast<int>((last_mid_ + 1) * 360.0 / width_ / slice_deg_);
    if (slice != last_slice_) {
      assembler_.mark_slice();
      last_slice_ = slice;
    }
  }
  // Hand the frame out as soon as its window is full: no need to wait for
  // the next frame's first packet.
  if (columns_ == window_columns_) close_frame(true);
  return status;
}

}  // namespace ramp::hal
