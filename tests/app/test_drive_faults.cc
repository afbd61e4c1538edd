// DriveFaultMonitor: each wheel driver fault of kDriveFaults stops the robot
// with its reason; a fault that does not latch clears once its cause has
// been gone for watchdog.fault_clear_s; a latched one holds until re-armed,
// and a re-arm while the cause is still there latches again.
#include <gtest/gtest.h>

#include <limits>

#include "app/runtime/drive_faults.hpp"

namespace ramp::app {
namespace {

constexpr std::int64_t kT0_ns = 50'000'000'000;
constexpr std::int64_t kCycle_ns = 50'000'000;  // 20 Hz

class DriveFaultsTest : public ::testing::Test {
 protected:
  DriveFaultsTest() : monitor_(params()) { fb_.phase = hal::WheelPhase::kOperational; }
  static DriveFaultParams params() {
    DriveFaultParams p;
    p.clear_s = 0.5;
    p.bus_off_latch_count = 3;
    p.bus_off_window_s = 10.0;
    p.max_speed_mps = 2.0;
    p.speed_margin_mps = 0.5;
    p.mismatch_mps = 1.0;
    p.mismatch_s = 0.5;
    return p;
  }
  // One cycle; returns the drive state the wheel side gives.
  DriveState cycle(std::uint16_t bits = hal::kWheelFaultNone) {
    fb_.faults = bits;
    t_ns_ += kCycle_ns;
    last_ = monitor_.observe(fb_, hal::WheelPhase::kOperational, commanded_, t_ns_);
    return wheel_drive_state(hal::WheelIo::kOk, hal::WheelPhase::kOperational, true, last_.stop);
  }
  void measured(double left_mps, double right_mps) {
    fb_.drives[0].velocity_mps = left_mps;
    fb_.drives[1].velocity_mps = right_mps;
    fb_.drives[0].velocity_fresh = fb_.drives[1].velocity_fresh = true;
  }
  // Cycles until the wheel side drives again; -1 if not within max_cycles.
  int cycles_to_clear(int max_cycles) {
    for (int i = 1; i <= max_cycles; ++i) {
      if (cycle() == DriveState::kDriving) return i;
    }
    return -1;
  }

  DriveFaultMonitor monitor_;
  hal::WheelFeedback fb_;
  WheelSpeeds commanded_;
  DriveFaultVerdict last_;
  std::int64_t t_ns_ = kT0_ns;
};

struct BitFault {
  std::uint16_t bit;
  DriveState state;
};

TEST_F(DriveFaultsTest, DriverReportedFaultsStopAndClearAfterTheHoldTime) {
  const BitFault cases[] = {
      {hal::kWheelFaultBusOff, DriveState::kCanBusOff},
      {hal::kWheelFaultSendRefused, DriveState::kCanSendRefused},
      {hal::kWheelFaultStatusStale, DriveState::kDriveFeedbackStale},
      {hal::kWheelFaultVelocityStale, DriveState::kDriveFeedbackStale},
      {hal::kWheelFaultNmtNotOperational, DriveState::kDriveNmtNotOperational},
  };
  for (const BitFault& c : cases) {
    DriveFaultMonitor fresh(params());
    monitor_ = fresh;
    ASSERT_EQ(cycle(), DriveState::kDriving);
    EXPECT_EQ(cycle(c.bit), c.state) << drive_state_name(c.state);
    EXPECT_NE(last_.onsets, 0u) << "counted once, at its onset";
    EXPECT_EQ(cycle(c.bit), c.state);
    EXPECT_EQ(last_.onsets, 0u);
    // Gone: held for fault_clear_s (0.5 s = 10 cycles), then driving again
    // without any re-arm.
    EXPECT_EQ(cycles_to_clear(20), 11) << drive_state_name(c.state);
    EXPECT_FALSE(monitor_.latched());
  }
}

TEST_F(DriveFaultsTest, ForeignMasterLatchesUntilReArmedAndReArmWithTheCauseLatchesAgain) {
  ASSERT_EQ(cycle(), DriveState::kDriving);
  EXPECT_EQ(cycle(hal::kWheelFaultForeignMaster), DriveState::kForeignMaster);
  EXPECT_TRUE(monitor_.latched());
  EXPECT_EQ(cycles_to_clear(200), -1) << "never a silent resume";
  EXPECT_EQ(cycle(), DriveState::kForeignMaster);
  // A re-arm while the other master still beats: latched again at once.
  monitor_.rearm();
  EXPECT_EQ(cycle(hal::kWheelFaultForeignMaster), DriveState::kForeignMaster);
  EXPECT_TRUE(monitor_.latched());
  // Cause gone, then re-armed: driving.
  for (int i = 0; i < 20; ++i) cycle();
  monitor_.rearm();
  EXPECT_EQ(cycle(), DriveState::kDriving);
}

TEST_F(DriveFaultsTest, RepeatedBusOffWithinTheWindowLatches) {
  // Two bus-offs that recover: each stops, each clears by itself.
  for (int n = 0; n < 2; ++n) {
    EXPECT_EQ(cycle(hal::kWheelFaultBusOff), DriveState::kCanBusOff);
    EXPECT_GT(cycles_to_clear(20), 0);
  }
  // The third within 10 s latches (it outranks the bus-off itself).
  EXPECT_EQ(cycle(hal::kWheelFaultBusOff), DriveState::kCanBusOffRepeated);
  EXPECT_EQ(cycles_to_clear(100), -1);
  monitor_.rearm();
  EXPECT_EQ(cycle(), DriveState::kDriving);
  // After a re-arm the count starts again: one more bus-off does not latch.
  EXPECT_EQ(cycle(hal::kWheelFaultBusOff), DriveState::kCanBusOff);
  EXPECT_GT(cycles_to_clear(20), 0);
}

TEST_F(DriveFaultsTest, BusOffsFartherApartThanTheWindowDoNotLatch) {
  for (int n = 0; n < 4; ++n) {
    EXPECT_EQ(cycle(hal::kWheelFaultBusOff), DriveState::kCanBusOff) << n;
    for (int i = 0; i < 120; ++i) cycle();  // 6 s apart: never 3 within 10 s
  }
  EXPECT_FALSE(monitor_.latched());
}

TEST_F(DriveFaultsTest, MeasuredSpeedBeyondThePlatformLimitStops) {
  commanded_ = {2.0, 2.0};
  measured(2.0, 2.4);  // within max 2.0 + margin 0.5
  EXPECT_EQ(cycle(), DriveState::kDriving);
  measured(2.0, 2.6);
  EXPECT_EQ(cycle(), DriveState::kWheelSpeedBeyondLimit);
  measured(std::numeric_limits<double>::quiet_NaN(), 0.0);
  EXPECT_EQ(cycle(), DriveState::kWheelSpeedBeyondLimit) << "a NaN speed is beyond any limit";
  measured(1.0, 1.0);
  EXPECT_EQ(cycles_to_clear(20), 11);
}

TEST_F(DriveFaultsTest, MeasuredSpeedFarFromTheCommandForLongStops) {
  commanded_ = {1.5, 1.5};
  measured(0.3, 1.5);  // 1.2 m/s off: tolerated for 0.5 s (a drive catching up)
  for (int i = 0; i < 10; ++i) ASSERT_EQ(cycle(), DriveState::kDriving) << i;
  EXPECT_EQ(cycle(), DriveState::kWheelSpeedFarFromCommand);
  measured(1.4, 1.5);
  EXPECT_EQ(cycles_to_clear(20), 11);
  // Stale feedback is no evidence either way.
  measured(0.0, 0.0);
  fb_.drives[0].velocity_fresh = false;
  for (int i = 0; i < 30; ++i) ASSERT_EQ(cycle(), DriveState::kDriving) << i;
}

TEST(WheelDriveState, ActsOnTheDriversResultAndPhase) {
  using hal::WheelIo;
  using hal::WheelPhase;
  const DriveFault none = DriveFault::kCount;
  EXPECT_EQ(wheel_drive_state(WheelIo::kOk, WheelPhase::kOperational, true, none),
            DriveState::kDriving);
  EXPECT_EQ(wheel_drive_state(WheelIo::kError, WheelPhase::kOperational, true, none),
            DriveState::kDriveFault)
      << "an error result stops even in phase operational";
  EXPECT_EQ(wheel_drive_state(WheelIo::kError, WheelPhase::kFault, true, none),
            DriveState::kDriveFault);
  EXPECT_EQ(wheel_drive_state(WheelIo::kDeactivate, WheelPhase::kRecovering, true, none),
            DriveState::kCanDown);
  EXPECT_EQ(wheel_drive_state(WheelIo::kDeactivate, WheelPhase::kRecovering, false, none),
            DriveState::kCanStarting);
  EXPECT_EQ(wheel_drive_state(WheelIo::kOk, WheelPhase::kBringUp, false, none),
            DriveState::kCanStarting);
  EXPECT_EQ(
      wheel_drive_state(WheelIo::kOk, WheelPhase::kOperational, true, DriveFault::kForeignMaster),
      DriveState::kForeignMaster);
}

TEST(DriveFaultTable, EveryFaultHasItsOwnReasonAndCounter) {
  for (std::size_t i = 0; i < kDriveFaults.size(); ++i) {
    EXPECT_EQ(&drive_fault_info(kDriveFaults[i].fault), &kDriveFaults[i]);
    EXPECT_TRUE(is_wheel_fault(kDriveFaults[i].state));
    EXPECT_TRUE(is_fault_stop(kDriveFaults[i].state));
    for (std::size_t j = 0; j < i; ++j) {
      EXPECT_NE(kDriveFaults[i].state, kDriveFaults[j].state);
      EXPECT_STRNE(kDriveFaults[i].counter, kDriveFaults[j].counter);
    }
  }
}

}  // namespace
}  // namespace ramp::app
