// Test helpers: decode a whole capture with one decoder.
#pragma once

#include <string>
#include <vector>

#include "ramp/core/types.hpp"
#include "ramp/hal/lidar/scan_assembler.hpp"
#include "ramp/hal/net/pcap_reader.hpp"

namespace ramp::test {

struct DecodedScan {
  std::vector<core::LidarPoint> points;
  hal::ScanInfo info;
};

// Feeds every datagram on `port` of the capture to decoder.decode() and
// collects the scans it closes (plus the trailing open one when flush).
template <class Decoder>
std::vector<DecodedScan> decode_capture(const std::string& path, Decoder& decoder, int port,
                                        bool flush = false) {
  std::vector<DecodedScan> scans;
  hal::PcapReader reader(path);
  hal::Datagram d;
  auto collect = [&] {
    if (decoder.assembler().scan_ready()) {
      const auto s = decoder.assembler().take_scan();
      scans.push_back({std::vector<core::LidarPoint>(s.points, s.points + s.count),
                       decoder.assembler().completed_info()});
    }
  };
  while (reader.next(d) == hal::PcapReader::Next::kDatagram) {
    if (port != 0 && d.dst_port != port) continue;
    decoder.decode(d.payload, d.size, d.stamp_s);
    collect();
  }
  if (flush) {
    decoder.flush();
    collect();
  }
  return scans;
}

}  // namespace ramp::test
