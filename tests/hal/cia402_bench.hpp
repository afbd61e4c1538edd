// The CiA 402 driver against two fake drives over a seqpacket pair, stepped
// in virtual time (no sleeps): shared by the CAN tests.
#pragma once

#include <memory>

#include "ramp/hal/can/cia402_driver.hpp"
#include "ramp/hal/can/fake_motor_controller.hpp"
#include "wheel_cycle.hpp"

namespace ramp::hal {

inline constexpr double kDt = 0.02;  // 50 Hz control loop

struct Cia402Bench {
  CanParams p;
  std::unique_ptr<Cia402WheelDriver> driver;
  std::unique_ptr<FakeCia402Drives> fake;
  double t = 0;
  explicit Cia402Bench(Cia402Channel ch = Cia402Channel::kRpdo,
                       void (*tweak)(CanParams&) = nullptr) {
    p.protocol = CanProtocol::kCia402;
    p.velocity_channel = ch;
    p.counts_per_mps = 1000.0;
    p.invert_right = true;
    if (tweak != nullptr) tweak(p);
    std::unique_ptr<FdCanTransport> a, b;
    seqpacket_pair(a, b);
    driver = std::make_unique<Cia402WheelDriver>(p, std::move(a));
    fake = std::make_unique<FakeCia402Drives>(p, std::move(b));
  }
  WheelCycle cycle(double l, double r) {
    fake->step(t);
    const WheelCycle s = wheel_cycle(*driver, l, r, t);
    fake->step(t);
    t += kDt;
    return s;
  }
  // The lifecycle form: read() then write(), as the control task does.
  WheelFeedback fb;
  WheelIo read_io = WheelIo::kOk, write_io = WheelIo::kOk;
  WheelStatus rw_cycle(double l, double r) {
    fake->step(t);
    read_io = driver->read(t, fb);
    WheelStatus s;
    write_io = driver->write(l, r, t, s);
    fake->step(t);
    t += kDt;
    return s;
  }
  // Cycles (read/write) until the driver reports phase want; -1 if it never does.
  int rw_cycles_until(WheelPhase want, int max_cycles, double l = 0.5, double r = 0.5) {
    for (int i = 0; i < max_cycles; ++i) {
      rw_cycle(l, r);
      if (fb.phase == want) return i;
    }
    return -1;
  }
  int cycles_to_operational(int max_cycles) {
    for (int i = 0; i < max_cycles; ++i) {
      if (cycle(0.5, 0.5).operational()) return i;
    }
    return -1;
  }
};

}  // namespace ramp::hal
