#include "ramp/hal/net/pcap_source.hpp"

#include <cerrno>
#include <ctime>

namespace ramp::hal {
namespace {
long long mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec * 1000000000LL + ts.tv_nsec;
}
}  // namespace

PcapSource::PcapSource(const std::string& path, double rate) : reader_(path), rate_(rate) {}

PacketSource::Status PcapSource::next(Datagram& out) noexcept {
  switch (reader_.next(out)) {
    case PcapReader::Next::kEnd:
      return Status::kEnd;
    case PcapReader::Next::kError:
      ++counters_.errors;
      return Status::kError;
    case PcapReader::Next::kDatagram:
      break;
  }
  ++counters_.datagrams;
  if (rate_ > 0.0) {
    if (!started_) {
      started_ = true;
      first_stamp_s_ = out.stamp_s;
      start_mono_ns_ = mono_ns();
    } else {
      const double dt_s = (out.stamp_s - first_stamp_s_) / rate_;
      if (dt_s > 0.0) {
        const long long due = start_mono_ns_ + static_cast<long long>(dt_s * 1e9);
        timespec ts{static_cast<time_t>(due / 1000000000LL), static_cast<long>(due % 1000000000LL)};
        while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
        }
      }
    }
  }
  return Status::kPacket;
}

}  // namespace ramp::hal
