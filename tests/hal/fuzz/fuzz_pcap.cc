// pcap reader (libpcap + our link/IP/UDP parsing and fragment reassembly).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <stdexcept>

#include "ramp/hal/net/pcap_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  std::FILE* f = fmemopen(const_cast<std::uint8_t*>(data), size, "rb");
  if (f == nullptr) return 0;
  try {
    ramp::hal::PcapReader r(f);
    ramp::hal::Datagram d;
    std::size_t sum = 0;
    for (int i = 0; i < 100000 && r.next(d) == ramp::hal::PcapReader::Next::kDatagram; ++i) {
      for (std::size_t k = 0; k < d.size; k += 64) sum += d.payload[k];  // touch the payload
    }
    (void)sum;
  } catch (const std::runtime_error&) {
  }
  return 0;
}
