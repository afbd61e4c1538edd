// Ouster decoder (both profiles) on arbitrary packets.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "pcap_feed.hpp"
#include "ramp/hal/lidar/ouster_decoder.hpp"

using namespace ramp::hal;

namespace {
OusterMetadata make(ouster::Profile p, int h) {
  OusterMetadata m;
  m.profile = p;
  m.pixels_per_column = h;
  m.columns_per_packet = 16;
  m.columns_per_frame = 1024;
  m.column_first = 0;
  m.column_last = 1023;
  for (int i = 0; i < h; ++i) {
    m.beam_altitude_deg.push_back(22.5 - 45.0 * i / h);
    m.beam_azimuth_deg.push_back((i % 4) * 1.5 - 3.0);
  }
  m.lidar_origin_to_beam_origin_mm = 15.8;
  m.lidar_to_sensor = {-1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1, 36.18, 0, 0, 0, 1};
  return m;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  LidarParams p;
  p.model = LidarModel::kOuster;
  p.min_range_m = 0.0;
  p.max_range_m = 500.0;
  // Built once (the direction table is large); state carries over between
  // inputs, which also exercises late / out-of-order handling.
  static OusterDecoder* decs[2] = {
      new OusterDecoder(p, make(ouster::Profile::kRng19Rfl8Sig16Nir16, 128)),
      new OusterDecoder(p, make(ouster::Profile::kLegacy, 32))};
  if (feed_pcap(data, size, [&](const Datagram& d) {
        for (OusterDecoder* x : decs) {
          x->decode(d.payload, d.size, d.stamp_s);
          if (x->assembler().scan_ready()) x->assembler().take_scan();
        }
      })) {
    return 0;
  }
  const bool legacy = data[0] & 1;
  OusterDecoder* dec = decs[legacy];
  ++data;
  --size;
  const std::size_t n = dec->layout().packet_bytes();
  // Tile the input to full packets so column decoding is reached.
  std::vector<std::uint8_t> pkt(n);
  for (int k = 0; k < 3 && size > 0; ++k) {
    for (std::size_t i = 0; i < n; ++i) pkt[i] = data[(i + k * 7) % size];
    dec->decode(pkt.data(), pkt.size(), 0.0);
  }
  dec->decode(data, size, 0.0);
  if (dec->assembler().scan_ready()) dec->assembler().take_scan();
  dec->flush();
  return 0;
}
