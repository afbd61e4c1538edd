// Where LiDAR datagrams come from: the live UDP receiver or a pcap replay.
// Both hand out the same Datagram; the payload stays valid until the next
// call. Thread: one reader. next() is noexcept and allocation-free.
#pragma once

#include <cstdint>
#include <string>

#include "ramp/hal/net/datagram.hpp"

namespace ramp::hal {

struct SourceCounters {
  std::uint64_t datagrams = 0;
  std::uint64_t batches = 0;       // recvmmsg calls that returned data
  std::uint64_t truncated = 0;     // datagram larger than the buffer (MSG_TRUNC)
  std::uint64_t errors = 0;        // recv errors other than EAGAIN
  std::uint64_t kernel_drops = 0;  // SO_RXQ_OVFL: dropped by the kernel (receive buffer full)
  std::uint64_t idle_polls = 0;    // next() returned kIdle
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
