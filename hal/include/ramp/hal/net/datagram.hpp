// One UDP datagram as a packet source hands it out. Non-owning: the bytes
// stay valid until the next call to the source's next().
#pragma once

#include <cstddef>
#include <cstdint>

namespace ramp::hal {

struct Datagram {
  const std::uint8_t* payload = nullptr;
  std::size_t size = 0;
  std::uint32_t src_ip = 0;  // host byte order
  std::uint32_t dst_ip = 0;
  std::uint16_t src_port = 0;
  std::uint16_t dst_port = 0;
  double stamp_s = 0.0;  // receive time: kernel timestamp (UDP) or capture time (pcap)
};

// Parses dotted-quad IPv4 text to host order; false if malformed.
bool parse_ipv4(const char* text, std::uint32_t& out) noexcept;

}  // namespace ramp::hal
