// Reads UDP datagrams (IPv4, Ethernet / VLAN / Linux cooked / raw IP link
// types) out of a pcap or pcapng file with libpcap, reassembling IP
// fragments. Configuration: the constructor throws on an unreadable file.
// next() is noexcept and allocation-free. Thread: one reader.
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "ramp/hal/net/datagram.hpp"
#include "ramp/hal/net/ip_reassembler.hpp"
#include "ramp/rt/counter.hpp"

namespace ramp::hal {

// Single writer (the reading thread); a copy is a snapshot (rt/counter.hpp).
struct PcapCounters {
  rt::Counter frames, datagrams, not_udp, truncated, fragments, reassembled, length_mismatch;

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

class PcapReader {
 public:
  enum class Next { kDatagram, kEnd, kError };
  explicit PcapReader(const std::string& path);
  // Takes ownership of an open stream (e.g. fmemopen for the fuzzer).
  explicit PcapReader(std::FILE* stream);
  ~PcapReader();
  PcapReader(const PcapReader&) = delete;
  PcapReader& operator=(const PcapReader&) = delete;

  Next next(Datagram& out) noexcept;
  const PcapCounters& counters() const noexcept { return counters_; }
  const std::string& error() const noexcept { return error_; }

  // Parses one link-layer frame; exposed for the fuzzer and the tests.
  bool parse_frame(const std::uint8_t* frame, std::size_t caplen, double stamp_s,
                   Datagram& out) noexcept;

 private:
  struct Handle;
  std::unique_ptr<Handle> handle_;
  int link_type_ = 0;
  IpReassembler reassembler_;
  PcapCounters counters_;
  std::string error_;
};

}  // namespace ramp::hal
