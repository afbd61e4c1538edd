#include "app/runtime/lidar_input.hpp"

#include <algorithm>

#include "ramp/rt/monotonic_clock.hpp"

namespace ramp::app {
namespace {

void add(std::atomic<std::uint64_t>& a, std::uint64_t n) noexcept {
  a.store(a.load(std::memory_order_relaxed) + n, std::memory_order_relaxed);
}

}  // namespace

LidarInput::LidarInput(std::unique_ptr<hal::LidarDriver> driver, SlicePool& pool,
                       std::atomic<std::int64_t>& last_scan_ns)
    : driver_(std::move(driver)), pool_(pool), last_scan_ns_(last_scan_ns) {}

void LidarInput::run(const std::atomic<bool>& stop) noexcept {
  while (!stop.load(std::memory_order_acquire)) {
    const auto r = driver_->poll(*this, 64);
    if (r == hal::LidarDriver::Poll::kEnd || r == hal::LidarDriver::Poll::kError) {
      counters_.ended.store(true, std::memory_order_release);
      return;
    }
  }
}

void LidarInput::on_slice(const core::ScanSlice& slice) noexcept {
  add(counters_.slices, 1);
  add(counters_.points, slice.count);
  SliceBuffer* b = pool_.acquire();
  if (b == nullptr) {
    add(counters_.slices_dropped, 1);
    return;
  }
  const std::size_t n = std::min(slice.count, b->points.size());
  if (n < slice.count) add(counters_.points_truncated, slice.count - n);
  std::copy_n(slice.points, n, b->points.data());
  b->count = n;
  b->scan_start_s = slice.scan_start_s;
  b->received_ns = rt::monotonic_now_ns();
  b->closes_scan = false;
  pool_.submit(b);
  last_scan_ns_.store(b->received_ns, std::memory_order_release);
}

void LidarInput::on_scan(const core::ScanSlice& /*scan*/, const hal::ScanInfo& /*info*/) noexcept {
  add(counters_.scans, 1);
}

}  // namespace ramp::app
