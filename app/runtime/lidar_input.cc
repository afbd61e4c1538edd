#include "app/runtime/lidar_input.hpp"

#include <algorithm>

#include "ramp/rt/monotonic_clock.hpp"

namespace ramp::app {
namespace {

std::unique_ptr<hal::LidarDriver> make_driver(const hal::LidarParams& params, bool loop,
                                              TimedSource*& timed) {
  TimedSource::Reopen reopen;
  if (loop && params.source == hal::LidarSourceKind::kPcap) {
    reopen = [params] { return hal::LidarDriver::make_source(params); };
  }
  auto source = std::make_unique<TimedSource>(hal::LidarDriver::make_source(params), reopen);
  timed = source.get();
  return std::make_unique<hal::LidarDriver>(params, std::move(source));
}

}  // namespace

LidarInput::LidarInput(const hal::LidarParams& params, const RuntimeParams& runtime,
                       SliceWriter slices, rt::ValueWriter<std::int64_t> last_scan_ns,
                       bool loop_recording)
    : source_(nullptr),
      driver_(make_driver(params, loop_recording, source_)),
      slices_(std::move(slices)),
      last_scan_ns_(std::move(last_scan_ns)),
      thread_{.name = "ramp-lidar", .cpu = runtime.io_cpu, .fifo_priority = runtime.lidar_priority},
      settings_pcap_(params.source == hal::LidarSourceKind::kPcap) {}

LidarInput::LidarInput(std::unique_ptr<hal::LidarDriver> driver, SliceWriter slices,
                       rt::ValueWriter<std::int64_t> last_scan_ns)
    : source_(nullptr),
      driver_(std::move(driver)),
      slices_(std::move(slices)),
      last_scan_ns_(std::move(last_scan_ns)) {}

std::string LidarInput::error() const {
  return source_ != nullptr ? source_->error() : std::string("LiDAR source error");
}

void LidarInput::run(const std::atomic<bool>& stop) noexcept {
  while (!stop.load(std::memory_order_acquire)) {
    const std::int64_t wait0 = source_ != nullptr ? source_->wait_ns() : 0;
    const std::int64_t t0 = rt::monotonic_now_ns();
    const auto r = driver_->poll(*this, 64);
    const std::int64_t t1 = rt::monotonic_now_ns();
    const std::int64_t waited = source_ != nullptr ? source_->wait_ns() - wait0 : 0;
    if (r == hal::LidarDriver::Poll::kPackets) decode_.record((t1 - t0) - waited);
    source_counters_ = driver_->source_counters();
    if (source_ != nullptr) {
      counters_.loops.set(source_->loops());
      if (settings_pcap_) pcap_counters_ = source_->pcap_counters();
    }
    if (r == hal::LidarDriver::Poll::kEnd || r == hal::LidarDriver::Poll::kError) {
      if (r == hal::LidarDriver::Poll::kError) {
        counters_.read_error.store(true, std::memory_order_release);
      }
      counters_.ended.store(true, std::memory_order_release);
      return;
    }
  }
}

void LidarInput::on_slice(const core::ScanSlice& slice) noexcept {
  ++counters_.slices;
  counters_.points += slice.count;
  const std::uint64_t seq = ++next_seq_;
  SliceBuffer* b = slices_.acquire();
  if (b == nullptr) {
    ++counters_.slices_dropped;
    return;
  }
  const std::size_t n = std::min(slice.count, b->points.size());
  if (n < slice.count) counters_.points_truncated += slice.count - n;
  std::copy_n(slice.points, n, b->points.data());
  b->count = n;
  b->scan_start_s = slice.scan_start_s;
  b->received_ns = rt::monotonic_now_ns();
  // The slice closed with the packet the source handed out last.
  b->last_packet_ns = source_ != nullptr ? source_->last_packet_ns() : b->received_ns;
  b->seq = seq;
  b->closes_scan = false;
  slices_.submit(b);
  if (last_scan_ns_.connected()) last_scan_ns_.store(b->received_ns);
}

void LidarInput::on_scan(const core::ScanSlice& /*scan*/, const hal::ScanInfo& /*info*/) noexcept {
  ++counters_.scans;
}

}  // namespace ramp::app
