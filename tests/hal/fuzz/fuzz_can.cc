// CAN codecs and protocol state machines on arbitrary frames and layouts:
// the DBC signal codec with a fuzzed layout, and both wheel drivers reading
// fuzzed frames from the bus.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>

#include "ramp/hal/can/can_signal_codec.hpp"
#include "ramp/hal/can/cia402_driver.hpp"
#include "ramp/hal/can/fake_motor_controller.hpp"
#include "ramp/hal/can/signal_driver.hpp"

using namespace ramp::hal;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 8) return 0;
  // 1. Signal codec round trip with a fuzzed layout.
  CanSignal s;
  s.start_bit = data[0] % 64;
  s.length_bits = 1 + data[1] % 32;
  s.big_endian = data[2] & 1;
  s.is_signed = data[2] & 2;
  s.dlc = 1 + data[3] % 8;
  s.scale = (data[4] + 1) / 16.0;
  if (signal_fits(s)) {
    std::uint8_t buf[8];
    std::memcpy(buf, data, 8);
    const std::int64_t raw = unpack_signal(s, buf);
    std::uint8_t out[8] = {};
    pack_signal(s, raw, out);
    if (unpack_signal(s, out) != raw) __builtin_trap();
    bool clamped;
    double phys;
    std::memcpy(&phys, data, 8);
    (void)signal_raw_from_physical(s, phys, clamped);
  }
  // 2. Both protocols fed fuzzed frames (16-byte records) and commands.
  CanParams p;
  p.velocity_channel = (data[5] & 1) ? Cia402Channel::kSdo : Cia402Channel::kRpdo;
  std::unique_ptr<FdCanTransport> a, b, c, d;
  try {
    seqpacket_pair(a, b);
    seqpacket_pair(c, d);
  } catch (const std::exception&) {
    return 0;
  }
  Cia402WheelDriver cia(p, std::move(a));
  CanParams sp;
  sp.protocol = CanProtocol::kSignals;
  SignalWheelDriver sig(sp, std::move(c));
  double t = 0;
  for (std::size_t off = 8; off + 16 <= size; off += 16) {
    CanFrame f;
    std::memcpy(&f, data + off, 16);
    b->send(f);
    d->send(f);
    double l, r;
    std::memcpy(&l, data + off, 8);
    std::memcpy(&r, data + off + 8, 8);
    cia.command(l, r, t);
    sig.command(l, r, t);
    t += (data[off] & 1) ? 0.02 : 1.0;
    CanFrame g;
    while (b->receive(g) == CanIo::kOk) {
    }
    while (d->receive(g) == CanIo::kOk) {
    }
  }
  return 0;
}
