// Velodyne decoder on arbitrary bytes: byte 0 picks the model and return
// handling, the rest is a stream of length-prefixed packets.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "pcap_feed.hpp"
#include "ramp/hal/lidar/velodyne_decoder.hpp"
#include "ramp/hal/lidar/velodyne_wire.hpp"

using namespace ramp::hal;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const LidarModel kModels[3] = {LidarModel::kVlp16, LidarModel::kVlp32c,
                                        LidarModel::kHdl32e};
  LidarParams p;
  p.model = kModels[data[0] % 3];
  p.cut_angle_deg = (data[0] >> 2) * 6.0;
  p.slice_deg = 10.0 + (data[0] >> 4) * 20.0;
  p.min_range_m = 0.0;
  p.max_range_m = 500.0;
  p.check_product_byte = (data[0] & 0x80) == 0;
  VelodyneDecoder dec(p, builtin_calibration(p.model));
  // A capture: every model decodes every datagram (mismatches are counted).
  if (feed_pcap(data, size, [&](const Datagram& d) {
        VelodynePosition pos;
        if (d.size == velodyne::kPositionPacketBytes)
          dec.decode_position(d.payload, d.size, pos);
        else
          dec.decode(d.payload, d.size, d.stamp_s);
        if (dec.assembler().scan_ready()) dec.assembler().take_scan();
      })) {
    return 0;
  }
  ++data;
  --size;
  // Whole packets of 1206 bytes (so the fuzzer reaches the decoding code),
  // then whatever is left as a short packet and a position packet.
  std::vector<std::uint8_t> pkt(velodyne::kDataPacketBytes);
  while (size >= pkt.size()) {
    dec.decode(data, pkt.size(), 0.0);
    data += pkt.size();
    size -= pkt.size();
    if (dec.assembler().slice_ready()) dec.assembler().take_slice();
    if (dec.assembler().scan_ready()) dec.assembler().take_scan();
  }
  dec.decode(data, size, 0.0);
  VelodynePosition pos;
  dec.decode_position(data, size, pos);
  dec.flush();
  return 0;
}
