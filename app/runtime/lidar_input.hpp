// The LiDAR thread: polls the driver (UDP or pcap replay), copies each slice
// into a pooled buffer for the mapper, and keeps the LiDAR watchdog fed.
// Runs on its own rt thread; everything after construction is real-time safe
// (but a looped recording reopens its file at each pass: benches only).
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>

#include "app/runtime/slice_pool.hpp"
#include "app/runtime/stage_timing.hpp"
#include "app/runtime/timed_source.hpp"
#include "ramp/hal/lidar/lidar_driver.hpp"
#include "ramp/rt/counter.hpp"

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

// The packet source's counters (receiver or pcap), copied into single-writer
// counters by the LiDAR thread after each poll, so any thread may read them.
struct LidarSourceCounters {
  rt::Counter datagrams, batches, truncated, errors, kernel_drops, idle_polls;

  void mirror(const hal::SourceCounters& c) noexcept {
    datagrams.set(c.datagrams);
    batches.set(c.batches);
    truncated.set(c.truncated);
    errors.set(c.errors);
    kernel_drops.set(c.kernel_drops);
    idle_polls.set(c.idle_polls);
  }
  template <class V>
  void visit(V& v) const {
    v.counter("datagrams", datagrams, "datagrams", "datagrams from the receiver / recording");
    v.counter("batches", batches, "calls", "recvmmsg calls that returned data");
    v.counter("truncated", truncated, "datagrams", "larger than the receive buffer");
    v.counter("errors", errors, "calls", "receive / read errors");
    v.counter("kernel_drops", kernel_drops, "datagrams", "dropped by the kernel (buffer full)");
    v.counter("idle_polls", idle_polls, "polls", "nothing arrived within the poll timeout");
  }
};

// A recording's counters (pcap replay), mirrored like the source's.
struct LidarPcapCounters {
  rt::Counter frames, datagrams, not_udp, truncated, fragments, reassembled, length_mismatch;

  void mirror(const hal::PcapCounters& c) noexcept {
    frames.set(c.frames);
    datagrams.set(c.datagrams);
    not_udp.set(c.not_udp);
    truncated.set(c.truncated);
    fragments.set(c.fragments);
    reassembled.set(c.reassembled);
    length_mismatch.set(c.length_mismatch);
  }
  template <class V>
  void visit(V& v) const {
    v.counter("frames", frames, "records", "capture records read");
    v.counter("datagrams", datagrams, "datagrams", "UDP datagrams handed out");
    v.counter("not_udp", not_udp, "records", "other link / network / transport protocols");
    v.counter("truncated", truncated, "records", "header or length past the captured bytes");
    v.counter("fragments", fragments, "fragments", "IP fragments fed to the reassembler");
    v.counter("reassembled", reassembled, "datagrams", "datagrams rebuilt from fragments");
    v.counter("length_mismatch", length_mismatch, "datagrams",
              "IP total length disagrees with the UDP length (kept)");
  }
};

class LidarInput final : public hal::LidarConsumer {
 public:
  // loop_recording: a pcap source starts again at its end (benches).
  LidarInput(const hal::LidarParams& params, SlicePool& pool,
             std::atomic<std::int64_t>& last_scan_ns, bool loop_recording = false);
  // Any driver (the simulator's packets): decode times then include the
  // source's waits, and a slice's last packet is taken as its hand-over.
  LidarInput(std::unique_ptr<hal::LidarDriver> driver, SlicePool& pool,
             std::atomic<std::int64_t>& last_scan_ns);

  // Thread body: polls until stop is set, the recording ends or the source
  // fails (read_error).
  void run(const std::atomic<bool>& stop) noexcept;

  void on_slice(const core::ScanSlice& slice) noexcept override;
  void on_scan(const core::ScanSlice& scan, const hal::ScanInfo& info) noexcept override;

  [[nodiscard]] const LidarInputCounters& counters() const noexcept { return counters_; }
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
  SlicePool& pool_;
  std::atomic<std::int64_t>& last_scan_ns_;
  std::uint64_t next_seq_ = 0;
  LidarInputCounters counters_;
  LidarSourceCounters source_counters_;
  LidarPcapCounters pcap_counters_;
  bool settings_pcap_ = false;  // the source is a recording
  StageTiming decode_;
};

}  // namespace ramp::app
