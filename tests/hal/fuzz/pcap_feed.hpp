// Fuzz input either raw or, when it starts with a pcap magic number, a pcap
// file whose UDP payloads are fed on: so the real captures seed the corpus.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "ramp/hal/net/pcap_reader.hpp"

template <class F>
bool feed_pcap(const std::uint8_t* data, std::size_t size, F&& on_datagram) {
  if (size < 24) return false;
  std::uint32_t magic;
  std::memcpy(&magic, data, 4);
  if (magic != 0xa1b2c3d4 && magic != 0xd4c3b2a1 && magic != 0xa1b23c4d && magic != 0x4d3cb2a1 &&
      magic != 0x0a0d0d0a) {
    return false;
  }
  std::FILE* f = fmemopen(const_cast<std::uint8_t*>(data), size, "rb");
  if (f == nullptr) return true;
  try {
    ramp::hal::PcapReader r(f);
    ramp::hal::Datagram d;
    for (int i = 0; i < 5000 && r.next(d) == ramp::hal::PcapReader::Next::kDatagram; ++i) {
      on_datagram(d);
    }
  } catch (const std::runtime_error&) {
  }
  return true;
}
