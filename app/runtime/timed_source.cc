#include "app/runtime/timed_source.hpp"

#include "ramp/hal/net/pcap_source.hpp"
#include "ramp/rt/counter_schema.hpp"
#include "ramp/rt/monotonic_clock.hpp"

namespace ramp::app {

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
      rt::add_counters(earlier_, inner_->counters());
      if (const auto* p = dynamic_cast<const hal::PcapSource*>(inner_.get())) {
        rt::add_counters(earlier_pcap_, p->pcap_counters());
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
    rt::add_counters(c, p->pcap_counters());
  return c;
}

hal::SourceCounters TimedSource::counters() const noexcept {
  hal::SourceCounters c = inner_->counters();
  rt::add_counters(c, earlier_);
  return c;
}

}  // namespace ramp::app
