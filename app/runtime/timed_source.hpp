// A packet source wrapper for the LiDAR thread: measures the time spent
// waiting in the source (receive, file read, replay pacing), so the decode
// stage can be timed without it, and remembers when the newest packet came
// out (the "last packet of a slice" the end-to-end latency starts from).
// Optionally loops a recording (benches: a short capture replayed for
// minutes), shifting the stamps so time keeps running forward.
// next() is noexcept; it allocates only when a loop reopens the recording.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "ramp/hal/net/packet_source.hpp"
#include "ramp/hal/net/pcap_reader.hpp"

namespace ramp::app {

class TimedSource final : public hal::PacketSource {
 public:
  using Reopen = std::function<std::unique_ptr<hal::PacketSource>()>;
  // reopen: empty for no looping.
  TimedSource(std::unique_ptr<hal::PacketSource> inner, Reopen reopen);

  Status next(hal::Datagram& out) noexcept override;
  hal::SourceCounters counters() const noexcept override;
  std::string error() const override { return inner_->error(); }

  // LiDAR thread only.
  [[nodiscard]] std::int64_t wait_ns() const noexcept { return wait_ns_; }
  [[nodiscard]] std::int64_t last_packet_ns() const noexcept { return last_packet_ns_; }
  [[nodiscard]] std::uint64_t loops() const noexcept { return loops_; }
  // The recording's own counters (all passes); zeros for a live source.
  [[nodiscard]] hal::PcapCounters pcap_counters() const noexcept;

 private:
  std::unique_ptr<hal::PacketSource> inner_;
  Reopen reopen_;
  hal::SourceCounters earlier_;  // counters of the recordings already looped
  hal::PcapCounters earlier_pcap_;
  std::int64_t wait_ns_ = 0;
  std::int64_t last_packet_ns_ = 0;
  std::uint64_t loops_ = 0;
  double first_stamp_s_ = 0.0, last_stamp_s_ = 0.0, shift_s_ = 0.0;
  bool have_first_ = false;
};

}  // namespace ramp::app
