// The LiDAR thread: polls the driver (UDP or pcap replay), copies each slice
// into a pooled buffer for the mapper, and keeps the LiDAR watchdog fed.
// Runs on its own rt thread; everything after construction is real-time safe.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>

#include "app/runtime/slice_pool.hpp"
#include "ramp/hal/lidar/lidar_driver.hpp"

namespace ramp::app {

struct LidarInputCounters {
  std::atomic<std::uint64_t> slices{0};
  std::atomic<std::uint64_t> scans{0};
  std::atomic<std::uint64_t> points{0};
  std::atomic<std::uint64_t> slices_dropped{0};    // mapper behind: no free buffer
  std::atomic<std::uint64_t> points_truncated{0};  // slice larger than a buffer
  std::atomic<bool> ended{false};                  // the recording is over

  template <class V>
  void visit(V& v) const {
    v.counter("lidar", "slices", slices.load(), "slices", "slices handed to the mapper");
    v.counter("lidar", "scans", scans.load(), "scans", "complete turns");
    v.counter("lidar", "points", points.load(), "points", "points handed to the mapper");
    v.counter("lidar", "slices_dropped", slices_dropped.load(), "slices",
              "mapper behind: no free buffer");
    v.counter("lidar", "points_truncated", points_truncated.load(), "points",
              "slice larger than a buffer");
  }
};

class LidarInput final : public hal::LidarConsumer {
 public:
  LidarInput(std::unique_ptr<hal::LidarDriver> driver, SlicePool& pool,
             std::atomic<std::int64_t>& last_scan_ns);

  // Thread body: polls until stop is set or the recording ends.
  void run(const std::atomic<bool>& stop) noexcept;

  void on_slice(const core::ScanSlice& slice) noexcept override;
  void on_scan(const core::ScanSlice& scan, const hal::ScanInfo& info) noexcept override;

  [[nodiscard]] const LidarInputCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const hal::LidarDriver& driver() const noexcept { return *driver_; }

 private:
  std::unique_ptr<hal::LidarDriver> driver_;
  SlicePool& pool_;
  std::atomic<std::int64_t>& last_scan_ns_;
  LidarInputCounters counters_;
};

}  // namespace ramp::app
