// The CiA 402 driver reports each run-time fault it sees on the bus in
// WheelFeedback::faults (the control cycle decides the stop, its hold and
// its latch: tests/app/test_drive_faults.cc), injected through the fake
// drives over a seqpacket pair in virtual time.
#include <gtest/gtest.h>

#include "cia402_bench.hpp"

namespace ramp::hal {
namespace {

class CanFaults : public ::testing::Test {
 protected:
  CanFaults() {
    b.driver->activate(b.t);
    EXPECT_GE(b.rw_cycles_until(WheelPhase::kOperational, 100), 0);
    b.rw_cycle(0.5, 0.5);
    EXPECT_EQ(b.fb.faults, kWheelFaultNone) << "a healthy bus reports nothing";
  }
  // Cycles until read() reports `bit`; -1 if it never does.
  int cycles_until(std::uint16_t bit, int max_cycles) {
    for (int i = 0; i < max_cycles; ++i) {
      b.rw_cycle(0.5, 0.5);
      if ((b.fb.faults & bit) != 0) return i;
    }
    return -1;
  }
  Cia402Bench b;
};

TEST_F(CanFaults, AHeartbeatOnRampsOwnCobIdFromSomeoneElseIsReported) {
  const std::uint8_t operational = cia402::kNmtOperational;
  b.fake->send_frame(make_frame(
      cia402::kHeartbeatBase + static_cast<std::uint32_t>(b.p.master_node_id), &operational, 1));
  EXPECT_EQ(cycles_until(kWheelFaultForeignMaster, 1), 0);
  EXPECT_EQ(b.driver->counters().foreign_master_heartbeats, 1u);
  b.rw_cycle(0.5, 0.5);
  EXPECT_EQ(b.fb.faults & kWheelFaultForeignMaster, 0) << "reported per read: the app latches";
}

TEST_F(CanFaults, ARunningDriveNotNmtOperationalIsReported) {
  const std::uint8_t pre_operational = 0x7F;
  b.fake->send_frame(make_frame(cia402::kHeartbeatBase + b.p.left_node_id, &pre_operational, 1));
  EXPECT_EQ(cycles_until(kWheelFaultNmtNotOperational, 1), 0);
}

TEST_F(CanFaults, VelocityFeedbackMissingBeyondItsTimeoutIsReported) {
  b.fake->faults().no_velocity = true;
  // feedback_timeout_s 0.2 s at 50 Hz: reported after about 10 cycles, not at once.
  const int n = cycles_until(kWheelFaultVelocityStale, 30);
  EXPECT_GE(n, 8);
  EXPECT_LE(n, 15);
  EXPECT_EQ(b.fb.faults & kWheelFaultStatusStale, 0) << "the statusword still arrives";
  b.fake->faults().no_velocity = false;
  b.rw_cycle(0.5, 0.5);
  b.rw_cycle(0.5, 0.5);
  b.rw_cycle(0.5, 0.5);
  EXPECT_EQ(b.fb.faults & kWheelFaultVelocityStale, 0);
}

TEST_F(CanFaults, StatuswordMissingIsReportedBeforeTheHeartbeatTimesOut) {
  b.fake->faults().silent = true;
  const int n = cycles_until(kWheelFaultStatusStale, 30);
  EXPECT_GE(n, 8);
  EXPECT_LT(n, 25) << "heartbeat_timeout_s is 0.5 s; the feedback timeout 0.2 s";
}

TEST_F(CanFaults, BusOffIsReportedEvenWhenFramesFlowRightAfter) {
  b.fake->send_error_frame(true);
  EXPECT_EQ(cycles_until(kWheelFaultBusOff, 1), 0);
  EXPECT_EQ(b.read_io, WheelIo::kError);
}

TEST_F(CanFaults, ARefusedSendIsReported) {
  b.fake.reset();  // the peer closed: every send is refused
  std::uint16_t seen = 0;
  for (int i = 0; i < 3; ++i) {
    WheelStatus st;
    (void)b.driver->write(0.5, 0.5, b.t, st);
    (void)b.driver->read(b.t, b.fb);
    seen |= b.fb.faults;
    b.t += kDt;
  }
  EXPECT_NE(seen & kWheelFaultSendRefused, 0);
  EXPECT_GT(b.driver->counters().send_failures, 0u);
}

}  // namespace
}  // namespace ramp::hal
