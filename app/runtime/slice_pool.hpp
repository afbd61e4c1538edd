// Hands LiDAR slices from the LiDAR thread to the mapper thread without
// allocating: a fixed pool of point buffers travels between them
// (rt::make_pool: free -> LiDAR thread fills -> full -> mapper consumes -> free).
#pragma once

#include <cstdint>
#include <vector>

#include "ramp/core/types.hpp"
#include "ramp/rt/channel.hpp"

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

using SliceWriter = rt::PoolWriter<SliceBuffer>;  // the LiDAR thread's end
using SliceReader = rt::PoolReader<SliceBuffer>;  // the mapper's end

// Configuration time: `buffers` buffers of `max_points` points each.
[[nodiscard]] inline rt::PoolEnds<SliceBuffer> make_slice_pool(std::size_t buffers,
                                                               std::size_t max_points) {
  return rt::make_pool<SliceBuffer>(buffers,
                                    [max_points](SliceBuffer& b) { b.points.resize(max_points); });
}

}  // namespace ramp::app
