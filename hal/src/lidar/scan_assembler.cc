#include "ramp/hal/lidar/scan_assembler.hpp"

#include <utility>

namespace ramp::hal {

ScanAssembler::ScanAssembler(std::size_t capacity_points)
    : capacity_(capacity_points), open_(capacity_points), done_(capacity_points) {}

void ScanAssembler::mark_slice() noexcept {
  if (open_count_ == slice_end_) return;  // nothing new: no empty slices
  slice_begin_ = slice_end_;
  slice_end_ = open_count_;
  slice_ready_ = true;
}

core::ScanSlice ScanAssembler::take_slice() noexcept {
  slice_ready_ = false;
  return {open_.data() + slice_begin_, slice_end_ - slice_begin_, open_start_s_};
}

void ScanAssembler::close(double start_s, double coverage_deg, bool complete) noexcept {
  // Swapping vectors swaps pointers only: no allocation, no copy.
  std::swap(open_, done_);
  done_count_ = open_count_;
  done_info_ = {sequence_++, start_s, coverage_deg, complete};
  open_count_ = slice_begin_ = slice_end_ = 0;
  slice_ready_ = false;
  scan_ready_ = true;
}

void ScanAssembler::reset() noexcept {
  open_count_ = done_count_ = slice_begin_ = slice_end_ = 0;
  slice_ready_ = scan_ready_ = false;
}

}  // namespace ramp::hal
