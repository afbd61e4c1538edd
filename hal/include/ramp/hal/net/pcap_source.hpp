// A pcap recording as a PacketSource, paced at the recorded rate (times a
// factor) or as fast as possible. Pacing sleeps until absolute deadlines on
// CLOCK_MONOTONIC (no drift, no catch-up bursts beyond real lateness).
#pragma once

#include <string>

#include "ramp/hal/net/packet_source.hpp"
#include "ramp/hal/net/pcap_reader.hpp"

namespace ramp::hal {

class PcapSource final : public PacketSource {
 public:
  // rate: 1 recorded pace, 2 twice as fast, 0 no pacing. Throws if unreadable.
  PcapSource(const std::string& path, double rate);
  Status next(Datagram& out) noexcept override;
  SourceCounters counters() const noexcept override { return counters_; }
  std::string error() const override { return reader_.error(); }
  const PcapCounters& pcap_counters() const noexcept { return reader_.counters(); }

 private:
  PcapReader reader_;
  double rate_;
  bool started_ = false;
  double first_stamp_s_ = 0.0;
  long long start_mono_ns_ = 0;
  SourceCounters counters_;
};

}  // namespace ramp::hal
