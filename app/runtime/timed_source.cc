#include "app/runtime/timed_source.hpp"

#include "ramp/hal/net/pcap_source.hpp"
#include "ramp/rt/monotonic_clock.hpp"

namespace ramp::app {
namespace {

void add(hal::PcapCounters& a, const hal::PcapCounters& b) noexcept {
  a.frames += b.frames;
  a.datagrams += b.datagrams;
  a.not_udp += b.not_udp;
  a.truncated += b.truncated;
  a.fragments += b.fragments;
  a.reassembled += b.reassembled;
  a.length_mismatch += b.length_mismatch;
}

void add(hal::SourceCounters& a, const hal::SourceCounters& b) noexcept {
  a.datagrams += b.datagrams;
  a.batches += b.batches;
  a.truncated += b.truncated;
  a.errors += b.errors;
  a.kernel_drops += b.kernel_drops;
  a.idle_polls += b.idle_polls;
}

}  // namespace

TimedSource::TimedSource(std::unique_ptr<hal::PacketSource> inner, Reopen reopen)
    : inner_(std::move(inner)), reopen_(std::move(reopen)) {}

hal::PacketSource::Status TimedSource::next(hal::Datagram& out) noexcept {
  const std::int64_t t0 = rt::monotonic_now_ns();
  Status st = inner_->next(out);
  if (st == Status::kEnd && reopen_) {
    // Loop: the next pass starts one packet gap after this one ended.
    std::unique_ptr<hal::PacketSource> again;
    try {
      again = reopen_();
    } catch (...) {
      again.reset();
    }
    if (again) {
      add(earlier_, inner_->counters());
      if (const auto* p = dynamic_cast<const hal::PcapSource*>(inner_.get())) {
        add(earlier_pcap_, p->pcap_counters());
      }
      inner_ = std::move(again);
      shift_s_ += last_stamp_s_ - first_stamp_s_ + 1e-3;
      have_first_ = false;
      ++loops_;
      st = inner_->next(out);
    }
  }
  const std::int64_t t1 = rt::monotonic_now_ns();
  wait_ns_ += t1 - t0;
  if (st == Status::kPacket) {
    if (!have_first_) {
      have_first_ = true;
      first_stamp_s_ = out.stamp_s;
    }
    last_stamp_s_ = out.stamp_s;
    out.stamp_s += shift_s_;
    last_packet_ns_ = t1;
  }
  return st;
}

hal::PcapCounters TimedSource::pcap_counters() const noexcept {
  hal::PcapCounters c = earlier_pcap_;
  if (const auto* p = dynamic_cast<const hal::PcapSource*>(inner_.get()))
    add(c, p->pcap_counters());
  return c;
}

hal::SourceCounters TimedSource::counters() const noexcept {
  hal::SourceCounters c = inner_->counters();
  add(c, earlier_);
  return c;
}

}  // namespace ramp::app
