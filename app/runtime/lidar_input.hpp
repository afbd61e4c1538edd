// The LiDAR thread: polls the driver (UDP or pcap replay), copies each slice
// into a pooled buffer for the mapper, and keeps the LiDAR watchdog fed.
// Runs on its own rt thread; everything after construction is real-time safe
// (but a looped recording reopens its file at each pass: benches only).
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>

#include "app/config/runtime_params.hpp"
#include "app/runtime/slice_pool.hpp"
#include "app/runtime/timed_source.hpp"
#include "ramp/hal/lidar/lidar_driver.hpp"
#include "ramp/rt/channel.hpp"
#include "ramp/rt/counter.hpp"
#include "ramp/rt/stage_timer.hpp"
#include "ramp/rt/thread_setup.hpp"

namespace ramp::app {

struct LidarInputCounters {
  rt::Counter slices;
  rt::Counter scans;
  rt::Counter points;
  rt::Counter slices_dropped;           // mapper behind: no free buffer
  rt::Counter points_truncated;         // slice larger than a buffer
  rt::Counter loops;                    // passes of a looped recording
  std::atomic<bool> ended{false};       // the LiDAR thread is done (end of recording or error)
  std::atomic<bool> read_error{false};  // ... because the source failed (not end of file)

  template <class V>
  void visit(V& v) const {
    v.counter("slices", slices, "slices", "slices handed to the mapper");
    v.counter("scans", scans, "scans", "complete turns");
    v.counter("points", points, "points", "points handed to the mapper");
    v.counter("slices_dropped", slices_dropped, "slices", "mapper behind: no free buffer");
    v.counter("points_truncated", points_truncated, "points", "slice larger than a buffer");
    v.counter("loops", loops, "passes", "passes of a looped recording (benches)");
  }
};

class LidarInput final : public hal::LidarConsumer {
 public:
  // loop_recording: a pcap source starts again at its end (benches).
  LidarInput(const hal::LidarParams& params, const RuntimeParams& runtime, SliceWriter slices,
             rt::ValueWriter<std::int64_t> last_scan_ns, bool loop_recording = false);
  // Any driver (the simulator's packets): decode times then include the
  // source's waits, and a slice's last packet is taken as its hand-over.
  // An unconnected last_scan_ns: the caller keeps the watchdog's clock.
  LidarInput(std::unique_ptr<hal::LidarDriver> driver, SliceWriter slices,
             rt::ValueWriter<std::int64_t> last_scan_ns);

  // Thread body: polls until stop is set, the recording ends or the source
  // fails (read_error).
  void run(const std::atomic<bool>& stop) noexcept;

  void on_slice(const core::ScanSlice& slice) noexcept override;
  void on_scan(const core::ScanSlice& scan, const hal::ScanInfo& info) noexcept override;

  [[nodiscard]] const LidarInputCounters& counters() const noexcept { return counters_; }
  // Its thread: runtime.lidar_priority on runtime.io_cpu.
  [[nodiscard]] const rt::ThreadAttrs& thread_attrs() const noexcept { return thread_; }
  [[nodiscard]] const hal::LidarDriver& driver() const noexcept { return *driver_; }
  // After the thread ended with read_error: what failed (main thread).
  [[nodiscard]] std::string error() const;

  template <class V>
  void visit(V& v) const {
    v.section("", counters_);
    const hal::LidarCounters decoder = driver_->counters();  // rt::Counter snapshot
    v.section("decoder", decoder);
    v.section("source", source_counters_);
    if (settings_pcap_) v.section("pcap", pcap_counters_);
  }
  template <class V>
  void visit_timings(V& v) const {
    v.timing("decode", decode_.ns, decode_.last_ns.load(std::memory_order_relaxed),
             "decode + scan assembly of one poll, waits for packets excluded");
  }

 private:
  TimedSource* source_;  // owned by driver_; null for a driver given whole
  std::unique_ptr<hal::LidarDriver> driver_;
  SliceWriter slices_;
  rt::ValueWriter<std::int64_t> last_scan_ns_;
  rt::ThreadAttrs thread_;
  std::uint64_t next_seq_ = 0;
  LidarInputCounters counters_;
  // The source's counters, copied by the LiDAR thread after each poll (a
  // snapshot into its own single-writer counters), so any thread may read them.
  hal::SourceCounters source_counters_;
  hal::PcapCounters pcap_counters_;
  bool settings_pcap_ = false;  // the source is a recording
  rt::StageTiming decode_;
};

}  // namespace ramp::app
