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

namespace ramp::hal {

struct PcapCounters {
  std::uint64_t frames = 0;           // records read
  std::uint64_t datagrams = 0;        // UDP datagrams handed out
  std::uint64_t not_udp = 0;          // other link / network / transport protocols
  std::uint64_t truncated = 0;        // header or length past the captured bytes
  std::uint64_t fragments = 0;        // IP fragments fed to the reassembler
  std::uint64_t reassembled = 0;      // datagrams rebuilt from fragments
  std::uint64_t length_mismatch = 0;  // IP total length disagrees with the UDP length (kept)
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
