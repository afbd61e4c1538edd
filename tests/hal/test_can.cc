// CAN: codec, seqpacket transport, CiA 402 and signal protocols against the
// fake controllers, with fault injection. No AF_CAN here: a socketpair
// carries struct can_frame records (the qemu test covers SocketCAN).
#include <gtest/gtest.h>
#include <linux/can/error.h>
#include <unistd.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <thread>

#include "cia402_bench.hpp"
#include "ramp/hal/can/can_signal_codec.hpp"
#include "ramp/hal/can/cia402_driver.hpp"
#include "ramp/hal/can/fake_motor_controller.hpp"
#include "ramp/hal/can/signal_driver.hpp"

namespace ramp::hal {
namespace {

TEST(CanCodec, FramesAndLittleEndian) {
  const std::uint8_t d[3] = {1, 2, 3};
  const CanFrame f = make_frame(0x123, d, 3);
  EXPECT_EQ(frame_id(f), 0x123u);
  EXPECT_EQ(f.can_dlc, 3);
  const CanFrame e = make_frame(0x02020480 | 5, d, 3, true);
  EXPECT_EQ(frame_id(e), 0x02020485u);
  EXPECT_TRUE(e.can_id & CAN_EFF_FLAG);
  std::uint8_t b[4];
  put_le(b, 0x11223344, 4);
  EXPECT_EQ(b[0], 0x44);
  EXPECT_EQ(get_le(b, 4), 0x11223344u);
}

TEST(CanCodec, DbcSignalsIntelAndMotorola) {
  CanSignal s;
  s.start_bit = 8;
  s.length_bits = 16;
  s.is_signed = true;
  std::uint8_t d[8] = {};
  pack_signal(s, -2, d);
  EXPECT_EQ(d[1], 0xFE);
  EXPECT_EQ(d[2], 0xFF);
  EXPECT_EQ(unpack_signal(s, d), -2);
  // Motorola 16-bit signal with MSB at DBC bit 7: bytes 0 (high), 1 (low).
  CanSignal m = s;
  m.big_endian = true;
  m.start_bit = 7;
  std::uint8_t e[8] = {};
  pack_signal(m, 0x1234, e);
  EXPECT_EQ(e[0], 0x12);
  EXPECT_EQ(e[1], 0x34);
  EXPECT_EQ(unpack_signal(m, e), 0x1234);
  // 12-bit unsigned Motorola, MSB at bit 3 of byte 0.
  CanSignal u = m;
  u.is_signed = false;
  u.length_bits = 12;
  u.start_bit = 3;
  std::uint8_t g[8] = {};
  pack_signal(u, 0xABC, g);
  EXPECT_EQ(g[0], 0x0A);
  EXPECT_EQ(g[1], 0xBC);
  EXPECT_EQ(unpack_signal(u, g), 0xABC);
  bool clamped = false;
  EXPECT_EQ(signal_raw_from_physical(s, 1e9, clamped), 32767);
  EXPECT_TRUE(clamped);
  EXPECT_EQ(signal_raw_from_physical(s, std::nan(""), clamped), 0);
  EXPECT_TRUE(clamped);
  CanSignal bad = s;
  bad.start_bit = 60;
  EXPECT_FALSE(signal_fits(bad));
}

TEST(CanTransport, SeqpacketKeepsRecordBoundaries) {
  std::unique_ptr<FdCanTransport> a, b;
  seqpacket_pair(a, b);
  for (int i = 0; i < 10; ++i) {
    const std::uint8_t d[1] = {static_cast<std::uint8_t>(i)};
    ASSERT_EQ(a->send(make_frame(0x100 + i, d, 1)), CanIo::kOk);
  }
  CanFrame f;
  for (int i = 0; i < 10; ++i) {
    ASSERT_EQ(b->receive(f), CanIo::kOk);
    EXPECT_EQ(frame_id(f), 0x100u + i);
    EXPECT_EQ(f.data[0], i);
  }
  EXPECT_EQ(b->receive(f), CanIo::kWouldBlock);
  // Error frames are counted, bus-off remembered, never handed out.
  CanFrame err{};
  err.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF;
  err.can_dlc = 8;
  a->send(err);
  EXPECT_EQ(b->receive(f), CanIo::kWouldBlock);
  EXPECT_EQ(b->counters().error_frames, 1u);
  EXPECT_TRUE(b->bus_off());
  // A full queue drops (counted) instead of blocking the control loop.
  int dropped = 0;
  for (int i = 0; i < 100000 && dropped == 0; ++i)
    dropped += a->send(make_frame(1, nullptr, 0)) == CanIo::kWouldBlock;
  EXPECT_EQ(dropped, 1);
  EXPECT_EQ(a->counters().tx_dropped, 1u);
  b.reset();
  EXPECT_EQ(a->send(make_frame(1, nullptr, 0)), CanIo::kClosed);
}

TEST(CanTransport, NamedSocketPath) {
  const std::string path = ::testing::TempDir() + "/ramp-can-test.sock";
  std::unique_ptr<FdCanTransport> server;
  std::thread t([&] { server = accept_seqpacket(path, 5.0); });
  std::unique_ptr<FdCanTransport> client;
  for (int i = 0; i < 200 && !client; ++i) {
    try {
      client = connect_seqpacket(path);
    } catch (const std::system_error&) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  t.join();
  ASSERT_TRUE(client && server);
  ASSERT_EQ(client->send(make_frame(0x42, nullptr, 0)), CanIo::kOk);
  CanFrame f;
  for (int i = 0; i < 100 && server->receive(f) != CanIo::kOk; ++i) usleep(1000);
  EXPECT_EQ(frame_id(f), 0x42u);
  EXPECT_THROW(connect_seqpacket("/nonexistent/dir/sock"), std::system_error);
}

TEST(CanTransport, SocketCanUnavailableIsAClearError) {
  // This kernel has no AF_CAN; the robot's has. Either way no crash.
  try {
    auto t = open_socketcan("ramp-no-such-if0");
    FAIL() << "an interface that does not exist opened";
  } catch (const std::system_error& e) {
    SUCCEED() << e.what();
  }
}

class Cia402Channels : public ::testing::TestWithParam<Cia402Channel> {};

TEST_P(Cia402Channels, BringsUpBothDrivesAndSendsVelocities) {
  Cia402Bench b(GetParam());
  const int n = b.cycles_to_operational(50);
  ASSERT_GE(n, 0) << "never operational";
  // NMT start, 7 SDO writes and 5 read-backs (one a cycle), the controlword sequence.
  EXPECT_LT(n, 20);
  EXPECT_EQ(b.fake->drive(0).mode, 3);
  EXPECT_DOUBLE_EQ(b.fake->heartbeat_period_s(), 0.125);  // 0x1017 = heartbeat_timeout_s / 4
  for (int i = 0; i < 5; ++i) b.cycle(1.25, 1.25);
  EXPECT_EQ(b.fake->drive(0).target_velocity, 1250);
  EXPECT_EQ(b.fake->drive(1).target_velocity, -1250);  // invert_right
  EXPECT_EQ(b.fake->drive(0).state, cia402::DriveState::kOperationEnabled);
  EXPECT_GT(b.driver->counters().commands_sent, 0u);
  EXPECT_EQ(b.driver->counters().sdo_timeouts, 0u);
  b.driver->deactivate(b.t);
  b.fake->step(b.t);
  EXPECT_EQ(b.fake->drive(0).target_velocity, 0);
}

INSTANTIATE_TEST_SUITE_P(RpdoAndSdo, Cia402Channels,
                         ::testing::Values(Cia402Channel::kRpdo, Cia402Channel::kSdo));

TEST(Cia402, NonFiniteAndOutOfLimitCommandsAreClampedNeverSent) {
  Cia402Bench b;
  ASSERT_GE(b.cycles_to_operational(50), 0);
  const auto st = b.cycle(std::numeric_limits<double>::quiet_NaN(), 99.0);
  b.fake->step(b.t);
  EXPECT_EQ(st.left_sent_mps, 0.0);
  EXPECT_EQ(st.right_sent_mps, b.p.max_wheel_mps);
  EXPECT_EQ(b.fake->drive(0).target_velocity, 0);
  EXPECT_EQ(b.fake->drive(1).target_velocity, -5000);
  b.cycle(std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(b.driver->counters().non_finite, 3u);
  EXPECT_EQ(b.driver->counters().clamped, 1u);
}

TEST(Cia402, DriveFaultIsResetAndRecovered) {
  Cia402Bench b;
  ASSERT_GE(b.cycles_to_operational(50), 0);
  b.fake->inject_fault(0);
  bool saw_fault = false;
  int back = -1;
  for (int i = 0; i < 50; ++i) {
    const auto st = b.cycle(0.3, 0.3);
    saw_fault |= st.faulted();
    if (saw_fault && st.operational()) {
      back = i;
      break;
    }
  }
  EXPECT_TRUE(saw_fault);
  EXPECT_GE(back, 0) << "not recovered";
  EXPECT_EQ(b.driver->counters().drive_faults, 1u);
  b.cycle(0.3, 0.3);
  EXPECT_EQ(b.fake->drive(0).target_velocity, 300);
}

TEST(Cia402, SilentDrivesTimeOutAndRecoverWhenBack) {
  Cia402Bench b;
  ASSERT_GE(b.cycles_to_operational(50), 0);
  b.fake->faults().silent = true;
  WheelCycle st;
  for (int i = 0; i < 40; ++i) st = b.cycle(0.3, 0.3);  // 0.8 s > heartbeat_timeout_s 0.5
  EXPECT_TRUE(st.faulted());
  EXPECT_GE(b.driver->counters().heartbeat_timeouts, 2u);  // both drives
  b.fake->faults().silent = false;
  EXPECT_GE(b.cycles_to_operational(100), 0);
}

TEST(Cia402, RebootedDriveIsBroughtUpAgain) {
  Cia402Bench b;
  ASSERT_GE(b.cycles_to_operational(50), 0);
  b.fake->reboot(1);
  b.cycle(0.2, 0.2);
  EXPECT_NE(b.driver->phase(1), Cia402WheelDriver::Phase::kRun);
  EXPECT_GE(b.cycles_to_operational(50), 0);
  b.cycle(0.2, 0.2);
  EXPECT_EQ(b.fake->drive(1).target_velocity, -200);
}

TEST(Cia402, DroppedFramesAndSdoAbortsAreSurvived) {
  Cia402Bench b(Cia402Channel::kSdo);
  b.fake->faults().drop_every = 5;
  ASSERT_GE(b.cycles_to_operational(200), 0);
  for (int i = 0; i < 50; ++i) b.cycle(0.4, 0.4);
  EXPECT_GT(b.fake->frames_dropped(), 0u);
  EXPECT_GT(b.driver->counters().sdo_timeouts, 0u);
  EXPECT_EQ(b.fake->drive(0).target_velocity, 400);
  b.fake->faults().drop_every = 0;
  b.fake->faults().reject_sdo = true;
  for (int i = 0; i < 5; ++i) b.cycle(0.4, 0.4);
  EXPECT_GT(b.driver->counters().sdo_aborts, 0u);
}

TEST(Cia402, ErrorFramesAndBusOffReportFault) {
  Cia402Bench b;
  ASSERT_GE(b.cycles_to_operational(50), 0);
  b.fake->send_error_frame(true);
  const auto st = b.cycle(0.1, 0.1);
  EXPECT_TRUE(st.faulted());
  EXPECT_EQ(b.driver->counters().bus_errors, 1u);
  EXPECT_GE(b.cycles_to_operational(10), 0);  // frames flowing again clear bus-off
}

TEST(Cia402, ClosedTransportIsFaultNotCrash) {
  Cia402Bench b;
  ASSERT_GE(b.cycles_to_operational(50), 0);
  b.fake.reset();
  const auto st = wheel_cycle(*b.driver, 0.1, 0.1, b.t);
  EXPECT_TRUE(st.faulted());
  EXPECT_FALSE(st.sent);
}

TEST(Cia402, DriveWatchdogStopsWhenCommandsStop) {
  // The drive's own command watchdog alone (test_can_feedback.cc has the
  // master-heartbeat reaction, which would otherwise act first).
  Cia402Bench b(Cia402Channel::kRpdo, [](CanParams& p) { p.consumer_heartbeat_timeout_s = 0.0; });
  ASSERT_GE(b.cycles_to_operational(50), 0);
  b.cycle(1.0, 1.0);
  for (int i = 0; i < 20; ++i) {
    b.fake->step(b.t);
    b.t += kDt;
  }
  EXPECT_EQ(b.fake->drive(0).target_velocity, 0);
  EXPECT_EQ(b.fake->watchdog_stops(), 2u);
}

TEST(SignalProtocol, PumaStyleExtendedFixedPoint) {
  // Puma / Jaguar: 29-bit ids 0x02020480|dev, int32 16.16 fixed-point RPM.
  CanParams p;
  p.protocol = CanProtocol::kSignals;
  p.counts_per_mps = 60.0 / (2 * std::numbers::pi * 0.15);  // rpm per m/s for a 0.15 m wheel
  for (auto* s : {&p.left_signal, &p.right_signal}) {
    s->extended = true;
    s->start_bit = 0;
    s->length_bits = 32;
    s->scale = 1.0 / 65536.0;
    s->dlc = 4;
  }
  p.left_signal.can_id = 0x02020480 | 1;
  p.right_signal.can_id = 0x02020480 | 2;
  std::unique_ptr<FdCanTransport> a, b;
  seqpacket_pair(a, b);
  SignalWheelDriver drv(p, std::move(a));
  FakeSignalController fake(p, std::move(b));
  const auto st = wheel_cycle(drv, 1.0, -0.5, 0.0);
  fake.step(0.0);
  EXPECT_TRUE(st.operational());
  EXPECT_NEAR(fake.left_units(), p.counts_per_mps * 1.0, 1e-4);
  EXPECT_NEAR(fake.right_units(), -p.counts_per_mps * 0.5, 1e-4);
  EXPECT_EQ(fake.frames(), 2u);
}

TEST(SignalProtocol, SharedFrameBigEndianAndClamping) {
  CanParams p;
  p.protocol = CanProtocol::kSignals;
  p.counts_per_mps = 100.0;
  p.left_signal = {0x321, false, 7, 16, true, true, 1.0, 0.0, 4};
  p.right_signal = {0x321, false, 23, 16, true, true, 1.0, 0.0, 4};
  std::unique_ptr<FdCanTransport> a, b;
  seqpacket_pair(a, b);
  auto sink = make_wheel_command_sink(p, std::move(a));
  FakeSignalController fake(p, std::move(b));
  wheel_cycle(*sink, 2.5, -std::numeric_limits<double>::infinity(), 0.0);
  fake.step(0.0);
  EXPECT_DOUBLE_EQ(fake.left_units(), 250.0);
  EXPECT_DOUBLE_EQ(fake.right_units(), 0.0);
  EXPECT_EQ(fake.frames(), 1u);
  EXPECT_EQ(sink->counters().non_finite, 1u);
  // A signal too narrow for max_wheel_mps clamps at its raw range (counted).
  p.left_signal.length_bits = 8;
  p.left_signal.start_bit = 7;
  p.right_signal.start_bit = 23;
  std::unique_ptr<FdCanTransport> c, d;
  seqpacket_pair(c, d);
  SignalWheelDriver narrow(p, std::move(c));
  wheel_cycle(narrow, 5.0, 0.0, 0.0);
  EXPECT_EQ(narrow.counters().clamped, 1u);
}

TEST(SignalProtocol, BadLayoutsAreRejectedWhileConfiguring) {
  CanParams p;
  p.protocol = CanProtocol::kSignals;
  p.left_signal = {0x10, false, 0, 16, false, true, 1.0, 0.0, 8};
  p.right_signal = {0x10, false, 8, 16, false, true, 1.0, 0.0, 8};  // overlaps
  std::unique_ptr<FdCanTransport> a, b;
  seqpacket_pair(a, b);
  EXPECT_THROW(SignalWheelDriver(p, std::move(a)), std::invalid_argument);
  p.right_signal.start_bit = 16;
  p.right_signal.can_id = 0x900;  // standard id out of range
  seqpacket_pair(a, b);
  EXPECT_THROW(SignalWheelDriver(p, std::move(a)), std::invalid_argument);
}

}  // namespace
}  // namespace ramp::hal
