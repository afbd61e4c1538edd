// Velodyne decoder on arbitrary bytes: byte 0 picks the model and return
// handling, the rest is a stream of length-prefixed packets.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "pcap_feed.hpp"
#include "ramp/hal/lidar/velodyne_decoder.hpp"
#include "ramp/hal/lidar/velodyne_wire.hpp"

using namespace ramp::hal;

namespace {

LidarParams params_for(std::uint8_t config) {
  static const LidarModel kModels[3] = {LidarModel::kVlp16, LidarModel::kVlp32c,
                                        LidarModel::kHdl32e};
  LidarParams p;
  p.model = kModels[config % 3];
  p.cut_angle_deg = (config >> 2) * 6.0;
  p.slice_deg = 10.0 + (config >> 4) * 20.0;
  p.min_range_m = 0.0;
  p.max_range_m = 500.0;
  p.check_product_byte = (config & 0x80) == 0;
  return p;
}

// A decoder owns two scan buffers sized for the slowest rotation (~16 MB):
// building one per input ran the target at about one input a second under
// ASan. The decoder of the last configuration byte is kept and reused by the
// inputs that share it; each input ends with a flush, so little state
// carries over (and what does is the same for the same input sequence).
VelodyneDecoder& decoder_for(std::uint8_t config) {
  static std::unique_ptr<VelodyneDecoder> dec;
  static int built_for = -1;
  if (built_for != config) {
    dec.reset();
    const LidarParams p = params_for(config);
    dec = std::make_unique<VelodyneDecoder>(p, builtin_calibration(p.model));
    built_for = config;
  }
  return *dec;
}

// Closes the input: what the flush completes is taken, so the next input
// starts from an empty assembler.
void end_input(VelodyneDecoder& dec) {
  dec.flush();
  if (dec.assembler().slice_ready()) dec.assembler().take_slice();
  if (dec.assembler().scan_ready()) dec.assembler().take_scan();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  VelodyneDecoder& dec = decoder_for(data[0]);
  // A capture: every model decodes every datagram (mismatches are counted).
  if (feed_pcap(data, size, [&](const Datagram& d) {
        VelodynePosition pos;
        if (d.size == velodyne::kPositionPacketBytes)
          dec.decode_position(d.payload, d.size, pos);
        else
          dec.decode(d.payload, d.size, d.stamp_s);
        if (dec.assembler().scan_ready()) dec.assembler().take_scan();
      })) {
    end_input(dec);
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
  end_input(dec);
  return 0;
}
