// CAN codecs and protocol state machines on arbitrary frames and layouts:
// the DBC signal codec with a fuzzed layout, the CiA 402 feedback decoder
// (heartbeat, emergency, statusword / velocity TPDOs with fuzzed COB-IDs and
// offset, SDO answers), and both wheel drivers reading fuzzed frames from the
// bus through the read()/write() lifecycle (always active, and toggled), under each
// fault-reset policy. Input: 8 header bytes, then 16-byte struct can_frame
// records (the corpus in corpus/fuzz_hal_can/ has this layout).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>

#include "../wheel_cycle.hpp"
#include "ramp/hal/can/can_signal_codec.hpp"
#include "ramp/hal/can/cia402_driver.hpp"
#include "ramp/hal/can/cia402_feedback.hpp"
#include "ramp/hal/can/fake_motor_controller.hpp"
#include "ramp/hal/can/signal_driver.hpp"

using namespace ramp::hal;

namespace {

// The decoder's promises: only whole fields are read, a part is reported only
// for one of our two nodes, malformed excludes every other part.
void check_decode(const CanFrame& f, const Cia402Layout& l) {
  const Cia402Message m = decode_cia402_frame(f, l);
  if (m.parts == 0) return;
  if (m.wheel != 0 && m.wheel != 1) __builtin_trap();
  if ((m.parts & Cia402Message::kMalformed) && m.parts != Cia402Message::kMalformed) {
    __builtin_trap();
  }
  const int dlc = f.can_dlc > 8 ? 8 : f.can_dlc;
  if ((m.parts & Cia402Message::kVelocity) && dlc < l.velocity_offset_B + 4) __builtin_trap();
  if ((m.parts & Cia402Message::kEmergency) && dlc < 8) __builtin_trap();
  if ((m.parts & Cia402Message::kStatusword) && dlc < 2) __builtin_trap();
}

void check_feedback(const WheelFeedback& fb) {
  for (const DriveFeedback& d : fb.drives) {
    if (!std::isfinite(d.velocity_mps)) __builtin_trap();
  }
  if (fb.faulted_drive < -1 || fb.faulted_drive > 1) __builtin_trap();
}

}  // namespace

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
  // The lifecycle driver's layout and policy from the header too.
  CanParams lp = p;
  lp.tpdo_status_base = 0x180 + 0x100 * (data[6] % 4);
  lp.tpdo_velocity_base = 0x180 + 0x100 * ((data[6] >> 2) % 4);
  lp.tpdo_velocity_offset_B =
      lp.tpdo_status_base == lp.tpdo_velocity_base ? 2 + data[7] % 3 : data[7] % 5;
  lp.fault_reset = static_cast<FaultResetPolicy>(data[5] % 3);
  lp.feedback_counts_per_mps = (data[4] & 1) ? 1e-6 : 0.0;  // tiny: large velocities, still finite
  const Cia402Layout layout = Cia402Layout::from(lp);
  std::unique_ptr<FdCanTransport> e, h;
  try {
    seqpacket_pair(e, h);
  } catch (const std::exception&) {
    return 0;
  }
  Cia402WheelDriver cia(p, std::move(a));
  Cia402WheelDriver life(lp, std::move(e));
  WheelFeedback fb;
  WheelStatus st;
  CanParams sp;
  sp.protocol = CanProtocol::kSignals;
  SignalWheelDriver sig(sp, std::move(c));
  double t = 0;
  for (std::size_t off = 8; off + 16 <= size; off += 16) {
    CanFrame f;
    std::memcpy(&f, data + off, 16);
    check_decode(f, layout);
    b->send(f);
    d->send(f);
    h->send(f);
    double l, r;
    std::memcpy(&l, data + off, 8);
    std::memcpy(&r, data + off + 8, 8);
    (void)wheel_cycle(cia, l, r, t);
    (void)wheel_cycle(sig, l, r, t);
    if (data[off + 1] & 1) life.activate(t);
    if ((data[off + 1] & 6) == 6) life.deactivate(t);
    if (data[off + 2] & 1) (void)life.request_fault_reset();
    (void)life.read(t, fb);
    check_feedback(fb);
    (void)life.write(l, r, t, st);
    if (st.sent && !(std::abs(st.left_sent_mps) <= lp.max_wheel_mps)) __builtin_trap();
    t += (data[off] & 1) ? 0.02 : 1.0;
    CanFrame g;
    while (b->receive(g) == CanIo::kOk) {
    }
    while (d->receive(g) == CanIo::kOk) {
    }
    while (h->receive(g) == CanIo::kOk) {
    }
  }
  return 0;
}
