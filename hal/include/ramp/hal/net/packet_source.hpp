// Where LiDAR datagrams come from: the live UDP receiver or a pcap replay.
// Both hand out the same Datagram; the payload stays valid until the next
// call. Thread: one reader. next() is noexcept and allocation-free.
#pragma once

#include <cstdint>
#include <string>

#include "ramp/hal/net/datagram.hpp"
#include "ramp/rt/counter.hpp"

namespace ramp::hal {

// Single writer (the reading thread); a copy is a snapshot (rt/counter.hpp).
struct SourceCounters {
  rt::Counter datagrams, batches, truncated, errors, kernel_drops, idle_polls;

  template <class V>
  void visit(V& v) const {
    v.counter("datagrams", datagrams, "datagrams", "datagrams from the receiver / recording");
    v.counter("batches", batches, "calls", "recvmmsg calls that returned data");
    v.counter("truncated", truncated, "datagrams", "larger than the receive buffer (MSG_TRUNC)");
    v.counter("errors", errors, "calls", "receive / read errors other than EAGAIN");
    v.counter("kernel_drops", kernel_drops, "datagrams",
              "dropped by the kernel (SO_RXQ_OVFL: receive buffer full)");
    v.counter("idle_polls", idle_polls, "polls", "nothing arrived within the poll timeout");
  }
};

class PacketSource {
 public:
  enum class Status { kPacket, kIdle, kEnd, kError };
  virtual ~PacketSource() = default;
  // kPacket: `out` filled. kIdle: nothing within the poll timeout (live).
  // kEnd: recording finished. kError: see error().
  virtual Status next(Datagram& out) noexcept = 0;
  virtual SourceCounters counters() const noexcept = 0;
  virtual std::string error() const = 0;
};

}  // namespace ramp::hal
