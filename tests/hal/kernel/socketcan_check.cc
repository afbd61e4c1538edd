// Runs inside the qemu guest (real Linux CAN stack, vcan0): the SocketCAN
// transport under both wheel protocols against the fake controllers on a
// second CAN_RAW socket of the same interface. Prints one line per check and
// exits 0 when all pass. Static binary: no gtest in the initramfs.
#include <linux/can/error.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <limits>
#include <string>
#include <system_error>

#include "../wheel_cycle.hpp"
#include "app/sim/can_drives.hpp"
#include "ramp/hal/can/cia402_driver.hpp"
#include "ramp/hal/can/fake_motor_controller.hpp"
#include "ramp/hal/can/signal_driver.hpp"

using namespace ramp::hal;

namespace {

int failures = 0;
void check(bool ok, const char* what) {
  std::printf("%s %s\n", ok ? "PASS" : "FAIL", what);
  if (!ok) ++failures;
}

void raw_round_trip(const std::string& ifname) {
  auto a = open_socketcan(ifname);
  auto b = open_socketcan(ifname);
  const std::uint8_t d[8] = {1, 2, 3, 4, 5, 6, 7, 8};
  check(a->send(make_frame(0x123, d, 8)) == CanIo::kOk, "raw: send standard frame");
  check(a->send(make_frame(0x1ABCDEF0, d, 4, true)) == CanIo::kOk, "raw: send extended frame");
  CanFrame f{};
  int got = 0;
  bool std_ok = false, ext_ok = false;
  for (int i = 0; i < 1000 && got < 2; ++i) {
    if (b->receive(f) == CanIo::kOk) {
      ++got;
      std_ok |= frame_id(f) == 0x123 && f.can_dlc == 8 && f.data[7] == 8;
      ext_ok |= frame_id(f) == 0x1ABCDEF0 && (f.can_id & CAN_EFF_FLAG) && f.can_dlc == 4;
    }
  }
  check(std_ok && ext_ok, "raw: other socket receives both (ids, dlc, payload)");
  // Non-blocking writes: flood until the queue refuses; it must be counted,
  // never block (ENOBUFS on a real controller, vcan may accept all).
  int refused = 0;
  for (int i = 0; i < 5000; ++i) refused += a->send(make_frame(0x7FF, d, 8)) != CanIo::kOk;
  check(a->counters().tx_dropped + a->counters().sent >= 5000 - a->counters().tx_errors,
        "raw: flood of 5000 frames never blocks; refusals counted");
  std::printf("     flood: sent %llu dropped %llu errors %llu\n",
              (unsigned long long)a->counters().sent, (unsigned long long)a->counters().tx_dropped,
              (unsigned long long)a->counters().tx_errors);
  (void)refused;
}

// CiA 402 on the guest's vcan interface, 1000 counts per m/s.
CanParams cia402_vcan_params(const std::string& ifname) {
  CanParams p;
  p.transport = CanTransportKind::kSocketCan;
  p.interface = ifname;
  p.counts_per_mps = 1000.0;
  return p;
}

void cia402_over_vcan(const std::string& ifname) {
  const CanParams p = cia402_vcan_params(ifname);
  Cia402WheelDriver drv(p, open_socketcan(ifname));
  FakeCia402Drives fake(p, open_socketcan(ifname));
  double t = 0;
  int operational_at = -1;
  for (int i = 0; i < 100 && operational_at < 0; ++i) {
    fake.step(t);
    if (wheel_cycle(drv, 0.5, -0.5, t).operational()) operational_at = i;
    fake.step(t);
    t += 0.02;
  }
  check(operational_at >= 0, "cia402 over vcan: both drives reach Operation Enabled");
  for (int i = 0; i < 5; ++i) {
    fake.step(t);
    wheel_cycle(drv, 0.75, -0.25, t);
    fake.step(t);
    t += 0.02;
  }
  check(fake.drive(0).target_velocity == 750 && fake.drive(1).target_velocity == -250,
        "cia402 over vcan: target velocities arrive (RPDO)");
  WheelFeedback fb;
  fake.step(t);
  drv.read(t, fb);
  check(fb.velocity_fresh() && std::fabs(fb.left_mps() - 0.75) < 1e-9 &&
            std::fabs(fb.right_mps() + 0.25) < 1e-9,
        "cia402 over vcan: measured velocities arrive (TPDO2, 0x606C)");
  check(fake.drive(0).consumer_entry == ((127u << 16) | 250u) && fake.drive(1).abort_option == 3 &&
            drv.counters().master_heartbeats > 0,
        "cia402 over vcan: drives consume ramp's heartbeat (0x1016), quick stop on loss (0x6007)");
  wheel_cycle(drv, std::numeric_limits<double>::quiet_NaN(), 1e6, t);
  fake.step(t);
  check(fake.drive(0).target_velocity == 0 && fake.drive(1).target_velocity == 5000 &&
            drv.counters().non_finite == 1 && drv.counters().clamped == 1,
        "cia402 over vcan: NaN -> 0 and out-of-limit clamped, counted");
}

void reconnect(const std::string& ifname) {
  CanParams p;
  p.transport = CanTransportKind::kSocketCan;
  p.interface = "nosuchcan9";
  auto missing = make_reconnecting_can_transport(p);  // start-up without the interface: no throw
  check(!missing->is_open() && !missing->reopen(),
        "reconnecting transport: missing interface waits");
  p.interface = ifname;
  auto t = make_reconnecting_can_transport(p);
  check(t->is_open() && t->reopen() && t->is_open() && t->counters().reopens == 2,
        "reconnecting transport: opens and reopens the interface");
  const std::uint8_t d[1] = {5};
  check(t->send(make_frame(0x77F, d, 1)) == CanIo::kOk,
        "reconnecting transport: sends after reopen");
}

void signals(const std::string& ifname) {
  CanParams p;
  p.protocol = CanProtocol::kSignals;
  p.counts_per_mps = 100.0;
  p.left_signal = {0x02020481, true, 0, 32, false, true, 1.0 / 65536.0, 0.0, 4};
  p.right_signal = {0x02020482, true, 0, 32, false, true, 1.0 / 65536.0, 0.0, 4};
  SignalWheelDriver drv(p, open_socketcan(ifname));
  FakeSignalController fake(p, open_socketcan(ifname));
  wheel_cycle(drv, 1.5, -2.0, 0.0);
  for (int i = 0; i < 100 && fake.frames() < 2; ++i) fake.step(0.0);
  check(std::fabs(fake.left_units() - 150.0) < 1e-3 && std::fabs(fake.right_units() + 200.0) < 1e-3,
        "signals over vcan: 29-bit 16.16 fixed-point speeds arrive");
}

// The HIL bench's CAN path (`ramp-sim hil --target-can IFACE`): the bench's
// simulated drives (sim::CanDrives on their own SocketCAN socket) against
// ramp's CiA 402 driver on another, over the real kernel's CAN stack.
// Commissioned and enabled, the commanded speeds become the wheels' speeds,
// the measured ones come back; when ramp falls silent the drives quick-stop
// on their own at the commissioned deceleration.
void hil_drives_over_vcan(const std::string& ifname) {
  const CanParams p = cia402_vcan_params(ifname);
  Cia402WheelDriver ramp_side(p, open_socketcan(ifname));
  ramp::sim::CanDrives bench(p, open_socketcan(ifname), 0.5);
  constexpr double dt_s = 0.02;
  double t = 0;
  auto bench_step = [&] { bench.step(t, dt_s, bench.left_mps(), bench.right_mps()); };
  for (int i = 0; i < 150 && !(bench.operational() && std::fabs(bench.left_mps() - 1.0) < 1e-9);
       ++i) {
    bench_step();
    wheel_cycle(ramp_side, 1.0, -0.5, t);
    bench_step();
    t += dt_s;
  }
  check(bench.operational() && std::fabs(bench.left_mps() - 1.0) < 1e-9 &&
            std::fabs(bench.right_mps() + 0.5) < 1e-9,
        "hil drives over vcan: commissioned, enabled, the commanded speeds drive the wheels");
  WheelFeedback fb;
  bench_step();
  ramp_side.read(t, fb);
  check(fb.velocity_fresh() && std::fabs(fb.left_mps() - 1.0) < 1e-9,
        "hil drives over vcan: the wheels' speeds come back to ramp");
  // ramp silent: no heartbeat, no command. The drives stop by themselves
  // once the consumer timeout passes, on their quick stop ramp.
  const double silent_at = t;
  double stopped_at = -1;
  while (t < silent_at + 2.0 && stopped_at < 0) {
    t += dt_s;
    bench_step();
    if (bench.left_mps() == 0.0 && bench.right_mps() == 0.0) stopped_at = t;
  }
  const double expected_s = p.consumer_heartbeat_timeout_s + 1.0 / p.quick_stop_decel_mps2;
  check(stopped_at > silent_at + expected_s - 0.1 && stopped_at < silent_at + expected_s + 0.1,
        "hil drives over vcan: ramp silent, the drives quick-stop after the heartbeat timeout");
  std::printf(
      "     ramp silent at %.2f s, wheels at rest %.2f s later (timeout %.2f s + 1 m/s at "
      "%.1f m/s^2)\n",
      silent_at, stopped_at - silent_at, p.consumer_heartbeat_timeout_s, p.quick_stop_decel_mps2);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string ifname = argc > 1 ? argv[1] : "vcan0";
  try {
    open_socketcan("nosuchcan9");
    check(false, "missing interface is an error");
  } catch (const std::system_error& e) {
    check(true, "missing interface is a clear error");
    std::printf("     (%s)\n", e.what());
  }
  try {
    raw_round_trip(ifname);
    cia402_over_vcan(ifname);
    hil_drives_over_vcan(ifname);
    reconnect(ifname);
    signals(ifname);
  } catch (const std::exception& e) {
    std::printf("FAIL exception: %s\n", e.what());
    ++failures;
  }
  std::printf("socketcan_check: %d failure(s)\n", failures);
  return failures == 0 ? 0 : 1;
}
