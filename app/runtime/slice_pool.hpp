// Hands LiDAR slices from the LiDAR thread to the mapper thread without
// allocating: a fixed pool of point buffers travels around two SPSC rings
// (free -> LiDAR thread fills -> full -> mapper consumes -> free).
#pragma once

#include <cstdint>
#include <vector>

#include "ramp/core/types.hpp"
#include "ramp/rt/spsc_ring.hpp"

namespace ramp::app {

struct SliceBuffer {
  std::vector<core::LidarPoint> points;  // capacity fixed at construction
  std::size_t count = 0;
  double scan_start_s = 0.0;
  std::int64_t received_ns = 0;     // CLOCK_MONOTONIC when handed over
  std::int64_t last_packet_ns = 0;  // CLOCK_MONOTONIC when its last packet left the source
  std::uint64_t seq = 0;            // slice number (1, 2, ...; dropped slices count too)
  bool closes_scan = false;         // the last slice of a turn

  [[nodiscard]] core::ScanSlice slice() const noexcept {
    return {points.data(), count, scan_start_s};
  }
};

class SlicePool {
 public:
  // Configuration time: `buffers` buffers of `max_points` points each.
  SlicePool(std::size_t buffers, std::size_t max_points)
      : storage_(buffers), free_(buffers), full_(buffers) {
    for (auto& b : storage_) {
      b.points.resize(max_points);
      (void)free_.try_push(&b);
    }
  }
  SlicePool(const SlicePool&) = delete;
  SlicePool& operator=(const SlicePool&) = delete;

  // LiDAR thread: a buffer to fill, or nullptr when the mapper is behind.
  [[nodiscard]] SliceBuffer* acquire() noexcept {
    SliceBuffer* b = nullptr;
    return free_.try_pop(b) ? b : nullptr;
  }
  // LiDAR thread: hands a filled buffer to the mapper (never fails: at most
  // `buffers` exist, and the full ring holds them all).
  void submit(SliceBuffer* b) noexcept { (void)full_.try_push(b); }
  // Mapper thread: the oldest filled buffer, or nullptr.
  [[nodiscard]] SliceBuffer* take() noexcept {
    SliceBuffer* b = nullptr;
    return full_.try_pop(b) ? b : nullptr;
  }
  // Mapper thread: gives a consumed buffer back.
  void release(SliceBuffer* b) noexcept { (void)free_.try_push(b); }

  [[nodiscard]] std::size_t max_points() const noexcept {
    return storage_.empty() ? 0 : storage_.front().points.size();
  }

 private:
  std::vector<SliceBuffer> storage_;
  rt::SpscRing<SliceBuffer*> free_;
  rt::SpscRing<SliceBuffer*> full_;
};

}  // namespace ramp::app
