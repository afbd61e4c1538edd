#include "ramp/hal/lidar/scan_assembler.hpp"

#include <utility>

namespace ramp::hal {

ScanAssembler::ScanAssembler(std::size_t capacity_points)
    : capacity_(capacity_points), open_(capacity_points), done_(capacity_points) {}

void ScanAssembler::mark_slice() noexcept {
  if (open_count_ == slice_end_) return;  // nothing new: no empty slices
  if (slice_ready_ && slice_seq_ == sequence_) {
    // The consumer has not taken the previous slice yet: grow it.
    slice_.count += open_count_ - slice_end_;
  } else {
    slice_ = {open_.data() + slice_end_, open_count_ - slice_end_, open_start_s_};
    slice_seq_ = sequence_;  // which scan the slice belongs to (never grow across scans)
  }
  slice_begin_ = slice_end_;
  slice_end_ = open_count_;
  slice_ready_ = true;
}

core::ScanSlice ScanAssembler::take_slice() noexcept {
  slice_ready_ = false;
  return slice_;
}

void ScanAssembler::close(double start_s, double coverage_deg, bool complete) noexcept {
  // Swapping vectors swaps pointers only: no allocation, no copy.
  std::swap(open_, done_);
  done_count_ = open_count_;
  done_info_ = {sequence_++, start_s, coverage_deg, complete};
  // A pending final slice stays valid: it points into the buffer that is
  // now done_ (swapping vectors keeps their storage).
  open_count_ = slice_begin_ = slice_end_ = 0;
  scan_ready_ = true;
}

void ScanAssembler::reset() noexcept {
  open_count_ = done_count_ = slice_begin_ = slice_end_ = 0;
  slice_ready_ = scan_ready_ = false;
}

}  // namespace ramp::hal
