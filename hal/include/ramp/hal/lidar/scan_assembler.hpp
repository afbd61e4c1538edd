// Double-buffered scan storage shared by the decoders.
//
// All storage is sized at construction; push() never allocates. A decoder
// appends points to the open scan, marks slice boundaries as the azimuth
// advances, and closes the scan at the cut. The closed scan stays readable
// (completed()) until the *next* scan closes, so a consumer must copy or
// finish with it within one turn of the sensor.
// Thread: the decoding thread only.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "ramp/core/types.hpp"

namespace ramp::hal {

struct ScanInfo {
  std::uint64_t sequence = 0;  // 0, 1, 2, ... per closed scan
  double start_s = 0.0;        // absolute time of time_s == 0 (host clock of the packets)
  double coverage_deg = 0.0;   // azimuth swept (Velodyne) or columns/width*360 (Ouster)
  bool complete = false;       // swept (nearly) a whole turn
};

class ScanAssembler {
 public:
  explicit ScanAssembler(std::size_t capacity_points);

  // Appends one point; returns false (and counts) when the scan is full.
  bool push(const core::LidarPoint& p) noexcept {
    if (open_count_ >= capacity_) {
      ++dropped_full_;
      return false;
    }
    open_[open_count_++] = p;
    return true;
  }
  core::LidarPoint* open_data() noexcept { return open_.data(); }
  std::size_t open_count() const noexcept { return open_count_; }
  void set_open_count(std::size_t n) noexcept { open_count_ = n < capacity_ ? n : capacity_; }
  std::size_t capacity() const noexcept { return capacity_; }
  // Absolute time of time_s == 0 of the open scan (set by the decoder at its first point).
  void set_open_start_s(double t) noexcept { open_start_s_ = t; }
  double open_start_s() const noexcept { return open_start_s_; }

  // Partial scans: the points pushed since the previous mark_slice().
  void mark_slice() noexcept;
  bool slice_ready() const noexcept { return slice_ready_; }
  // The points since the slice last taken (valid until the next scan
  // closes; the final slice of a scan is still handed out after close()).
  // Clears slice_ready().
  core::ScanSlice take_slice() noexcept;

  // Closes the open scan: it becomes completed(); a new empty scan opens.
  void close(double start_s, double coverage_deg, bool complete) noexcept;
  bool scan_ready() const noexcept { return scan_ready_; }
  core::ScanSlice take_scan() noexcept {
    scan_ready_ = false;
    return completed();
  }
  core::ScanSlice completed() const noexcept {
    return {done_.data(), done_count_, done_info_.start_s};
  }
  const ScanInfo& completed_info() const noexcept { return done_info_; }
  std::uint64_t dropped_full() const noexcept { return dropped_full_; }
  void reset() noexcept;

 private:
  std::size_t capacity_;
  std::vector<core::LidarPoint> open_, done_;
  std::size_t open_count_ = 0, done_count_ = 0;
  std::size_t slice_begin_ = 0, slice_end_ = 0;
  bool slice_ready_ = false, scan_ready_ = false;
  double open_start_s_ = 0.0;
  ScanInfo done_info_;
  core::ScanSlice slice_;
  std::uint64_t slice_seq_ = 0;
  std::uint64_t sequence_ = 0, dropped_full_ = 0;
};

}  // namespace ramp::hal
