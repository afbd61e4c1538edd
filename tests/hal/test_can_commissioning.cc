// CiA 402 commissioning at bring-up: every stop-behaviour object written and
// read back; a drive that refuses one or reads back another value is not
// enabled and says why, unless the object is named optional. And the fake
// drive's side of it: range checks with SDO aborts, uploads, and its own
// stops at 0x6085 / 0x605A / 0x605B. Against the fake drives over seqpacket
// sockets, in virtual time.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "cia402_bench.hpp"
#include "ramp/hal/can/cia402_commissioning.hpp"

namespace ramp::hal {
namespace {

using cia402::DriveState;
using Kind = CommissioningFault::Kind;

TEST(Cia402Commissioning, EveryObjectIsWrittenAndReadBack) {
  Cia402Bench b(Cia402Channel::kRpdo, [](CanParams& p) {
    p.quick_stop_option = QuickStopOption::kQuickStopRampStay;
    p.shutdown_option = ShutdownOption::kSlowDownRamp;
    p.quick_stop_decel_mps2 = 2.5;
  });
  b.driver->activate(b.t);
  ASSERT_GE(b.rw_cycles_until(WheelPhase::kOperational, 50), 0);
  for (int w = 0; w < 2; ++w) {
    const auto& d = b.fake->drive(w);
    EXPECT_EQ(d.consumer_entry, (127u << 16) | 250u);
    EXPECT_EQ(d.abort_option, 3);
    EXPECT_EQ(d.quick_stop_option, 6);
    EXPECT_EQ(d.shutdown_option, 1);
    EXPECT_EQ(d.quick_stop_decel, 2500u);  // 2.5 m/s^2 * counts_per_mps 1000
    EXPECT_EQ(d.mode, 3);
    EXPECT_EQ(b.fb.drives[static_cast<std::size_t>(w)].commissioning.kind, Kind::kNone);
  }
  EXPECT_EQ(b.driver->counters().commissioning_failures, 0u);
  EXPECT_EQ(b.driver->counters().sdo_aborts, 0u);
}

// One object, refused or read back wrong, on the right drive.
struct ObjectCase {
  std::uint16_t index;
  const char* name;
  bool refuse;  // else misread
};

class RefusedObject : public ::testing::TestWithParam<ObjectCase> {};

TEST_P(RefusedObject, KeepsThatDriveDisabledWithItsReason) {
  const ObjectCase c = GetParam();
  Cia402Bench b;
  (c.refuse ? b.fake->faults().refuse : b.fake->faults().misread) = {c.index, 1};
  b.driver->activate(b.t);
  for (int i = 0; i < 60; ++i) b.rw_cycle(0.5, 0.5);
  EXPECT_EQ(b.fb.phase, WheelPhase::kFault);
  EXPECT_EQ(b.read_io, WheelIo::kError);
  EXPECT_EQ(b.fb.faulted_drive, 1);
  const CommissioningFault& f = b.fb.drives[1].commissioning;
  EXPECT_EQ(f.kind, c.refuse ? Kind::kRefused : Kind::kMismatch);
  EXPECT_EQ(f.index, c.index);
  if (c.refuse) {
    EXPECT_EQ(f.abort_code, cia402::kAbortValueRange);
  } else {
    EXPECT_NE(f.read, f.wrote);
  }
  EXPECT_NE(b.fake->drive(1).state, DriveState::kOperationEnabled);
  EXPECT_EQ(b.fake->drive(1).velocity_frames, 0u);
  EXPECT_EQ(b.fb.drives[0].commissioning.kind, Kind::kNone);   // the other drive took it all
  EXPECT_EQ(b.driver->counters().commissioning_failures, 1u);  // once, not once a cycle
  char text[160];
  format_wheel_fault(b.fb, b.p, text, sizeof text);
  const std::string reason(text);
  EXPECT_NE(reason.find("right drive (node 2): not enabled"), std::string::npos) << reason;
  EXPECT_NE(reason.find(c.name), std::string::npos) << reason;
  EXPECT_NE(reason.find(c.refuse ? "refused" : "reads"), std::string::npos) << reason;
}

INSTANTIATE_TEST_SUITE_P(EachCheckedObject, RefusedObject,
                         ::testing::Values(ObjectCase{0x1016, "consumer_heartbeat", true},
                                           ObjectCase{0x1016, "consumer_heartbeat", false},
                                           ObjectCase{0x6007, "abort_connection", true},
                                           ObjectCase{0x6007, "abort_connection", false},
                                           ObjectCase{0x605A, "quick_stop_option", true},
                                           ObjectCase{0x605A, "quick_stop_option", false},
                                           ObjectCase{0x605B, "shutdown_option", true},
                                           ObjectCase{0x605B, "shutdown_option", false},
                                           ObjectCase{0x6085, "quick_stop_decel", true},
                                           ObjectCase{0x6085, "quick_stop_decel", false}),
                         [](const auto& info) {
                           return std::string(info.param.name) +
                                  (info.param.refuse ? "_refused" : "_misread");
                         });

TEST(Cia402Commissioning, ADriveRebootedAfterARefusalIsCommissionedAgain) {
  Cia402Bench b;
  b.fake->faults().refuse = {cia402::kQuickStopDecel, 0};
  b.driver->activate(b.t);
  ASSERT_GE(b.rw_cycles_until(WheelPhase::kFault, 60), 0);
  EXPECT_EQ(b.fb.faulted_drive, 0);
  b.fake->faults().refuse = {};
  b.fake->reboot(0);  // the boot-up message restarts its bring-up
  ASSERT_GE(b.rw_cycles_until(WheelPhase::kOperational, 60), 0);
  EXPECT_EQ(b.fake->drive(0).quick_stop_decel, 3000u);
}

TEST(Cia402Commissioning, AnObjectNamedOptionalIsTolerated) {
  Cia402Bench b(Cia402Channel::kRpdo, [](CanParams& p) {
    p.optional_objects = {"quick_stop_decel", "shutdown_option"};
  });
  b.fake->faults().refuse = {cia402::kQuickStopDecel, -1};
  b.fake->faults().misread = {cia402::kShutdownOption, 0};
  b.driver->activate(b.t);
  ASSERT_GE(b.rw_cycles_until(WheelPhase::kOperational, 60), 0);
  EXPECT_EQ(b.driver->counters().commissioning_failures, 0u);
  EXPECT_EQ(b.driver->counters().commissioning_tolerated, 3u);  // 0x6085 twice, 0x605B once
  EXPECT_EQ(b.fake->drive(0).quick_stop_decel, FakeCia402Drives::kFactoryDecel);
}

TEST(Cia402Commissioning, UnknownOrRepeatedOptionalNamesAreRejected) {
  std::vector<std::string> problems;
  check_optional_objects({"quick_stop_decel", "quick_stop_decel", "brakes"}, problems);
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_NE(problems[0].find("each name once"), std::string::npos) << problems[0];
  EXPECT_NE(problems[1].find("can.optional_objects: found 'brakes', allowed: one of"),
            std::string::npos)
      << problems[1];
  EXPECT_NE(problems[1].find("'consumer_heartbeat'"), std::string::npos) << problems[1];
  CanParams p;
  p.optional_objects = {"brakes"};
  std::unique_ptr<FdCanTransport> a, c;
  seqpacket_pair(a, c);
  EXPECT_THROW(Cia402WheelDriver(p, std::move(a)), std::invalid_argument);
}

TEST(Cia402Commissioning, DecelerationIsInDriveUnits) {
  CanParams p;
  p.counts_per_mps = 4096.0 * 20.0 / (2.0 * 3.14159265358979 * 0.3);  // encoder, gear, radius
  p.quick_stop_decel_mps2 = 2.0;
  EXPECT_EQ(quick_stop_decel_counts(p),
            static_cast<std::uint32_t>(std::nearbyint(2.0 * p.counts_per_mps)));
}

// The fake drive on its own, spoken to by raw frames.
struct RawDrive {
  CanParams p;
  std::unique_ptr<FdCanTransport> host;
  std::unique_ptr<FakeCia402Drives> fake;
  double t = 0.0;
  RawDrive() {
    std::unique_ptr<FdCanTransport> far;
    seqpacket_pair(host, far);
    fake = std::make_unique<FakeCia402Drives>(p, std::move(far));
  }
  // One expedited SDO to node 1; the answer's command and data.
  wire::Sdo sdo(std::uint8_t command, std::uint16_t index, std::uint32_t value) {
    const wire::Sdo req{command, index, 0, value};
    std::uint8_t d[8];
    std::memcpy(d, &req, sizeof d);
    host->send(make_frame(cia402::kSdoRxBase + 1, d, 8));
    fake->step(t);
    CanFrame f;
    wire::Sdo answer{};
    while (host->receive(f) == CanIo::kOk) {
      if (frame_id(f) == cia402::kSdoTxBase + 1) std::memcpy(&answer, f.data, sizeof answer);
    }
    return answer;
  }
  void controlword(std::uint16_t cw, std::int32_t velocity) {
    std::uint8_t d[6];
    put_le(d, cw, 2);
    put_le(d + 2, static_cast<std::uint32_t>(velocity), 4);
    host->send(make_frame(cia402::kRpdo1Base + 1, d, 6));
    fake->step(t);
  }
  // NMT start, then Shutdown, Switch On, Enable Operation at `velocity`.
  void enable(std::int32_t velocity) {
    const std::uint8_t nmt[2] = {cia402::kNmtStart, 1};
    host->send(make_frame(cia402::kNmtId, nmt, 2));
    fake->step(t);
    for (std::uint16_t cw :
         {cia402::kCwShutdown, cia402::kCwSwitchOn, cia402::kCwEnableOperation}) {
      controlword(cw, velocity);
    }
  }
  // Steps the fake at 10 ms until node 1's demand is 0; the time it took.
  double seconds_to_standstill() {
    const double t0 = t;
    while (fake->drive(0).demand_velocity != 0 && t - t0 < 10.0) {
      t += 0.01;
      fake->step(t);
    }
    return t - t0;
  }
};

TEST(FakeCia402, OutOfRangeValuesAreRefusedAndStoredOnesReadBack) {
  RawDrive r;
  EXPECT_EQ(r.sdo(cia402::kSdoWrite2, cia402::kQuickStopOption, 9).command, cia402::kSdoAbort);
  EXPECT_EQ(r.sdo(cia402::kSdoWrite2, cia402::kQuickStopOption, 9).data, cia402::kAbortValueRange);
  EXPECT_EQ(r.sdo(cia402::kSdoWrite2, cia402::kShutdownOption, 2).data, cia402::kAbortValueRange);
  EXPECT_EQ(r.sdo(cia402::kSdoWrite2, cia402::kAbortConnectionOption, 4).data,
            cia402::kAbortValueRange);
  EXPECT_EQ(r.sdo(cia402::kSdoWrite4, cia402::kQuickStopDecel, 0).data, cia402::kAbortValueRange);
  EXPECT_EQ(r.sdo(cia402::kSdoWrite2, cia402::kQuickStopOption, 6).command, cia402::kSdoWriteAck);
  EXPECT_EQ(r.sdo(cia402::kSdoWrite4, cia402::kQuickStopDecel, 1234).command, cia402::kSdoWriteAck);
  wire::Sdo a = r.sdo(cia402::kSdoRead, cia402::kQuickStopOption, 0);
  EXPECT_EQ(a.command, cia402::sdo_read_answer(2));
  EXPECT_EQ(a.data, 6u);
  a = r.sdo(cia402::kSdoRead, cia402::kQuickStopDecel, 0);
  EXPECT_EQ(a.command, cia402::sdo_read_answer(4));
  EXPECT_EQ(a.data, 1234u);
  EXPECT_EQ(r.sdo(cia402::kSdoRead, 0x2000, 0).data, cia402::kAbortNoObject);
}

TEST(FakeCia402, QuickStopFollowsTheQuickStopDeceleration) {
  RawDrive r;
  r.sdo(cia402::kSdoWrite4, cia402::kQuickStopDecel, 4000);  // units / s
  r.enable(2000);
  ASSERT_EQ(r.fake->drive(0).state, DriveState::kOperationEnabled);
  ASSERT_EQ(r.fake->drive(0).demand_velocity, 2000);
  r.controlword(0x0002, 0);  // quick stop
  EXPECT_EQ(r.fake->drive(0).state, DriveState::kQuickStop);
  r.t += 0.25;
  r.fake->step(r.t);
  EXPECT_NEAR(r.fake->drive(0).demand_velocity, 1000, 1);  // 2000 - 4000 * 0.25
  EXPECT_NEAR(r.seconds_to_standstill(), 0.25, 0.011);
  EXPECT_EQ(r.fake->drive(0).state, DriveState::kSwitchOnDisabled);  // code 2: then disabled
}

TEST(FakeCia402, QuickStopStaysActiveWithAStayCode) {
  RawDrive r;
  r.sdo(cia402::kSdoWrite2, cia402::kQuickStopOption, 6);
  r.sdo(cia402::kSdoWrite4, cia402::kQuickStopDecel, 8000);
  r.enable(-2000);
  r.controlword(0x000B, 0);  // quick stop, the other bits of Enable Operation kept
  EXPECT_NEAR(r.seconds_to_standstill(), 0.25, 0.011);
  EXPECT_EQ(r.fake->drive(0).state, DriveState::kQuickStop);
}

TEST(FakeCia402, ShutdownFollowsItsOptionCode) {
  RawDrive r;
  r.sdo(cia402::kSdoWrite2, cia402::kShutdownOption, 0);  // disable drive function
  r.enable(2000);
  r.controlword(cia402::kCwShutdown, 0);
  EXPECT_EQ(r.fake->drive(0).state, DriveState::kReadyToSwitchOn);
  EXPECT_EQ(r.fake->drive(0).demand_velocity, 0);         // power stage off at once
  r.sdo(cia402::kSdoWrite2, cia402::kShutdownOption, 1);  // slow down ramp (0x6084)
  r.sdo(cia402::kSdoWrite4, cia402::kProfileDecel, 1000);
  r.enable(2000);
  r.controlword(cia402::kCwShutdown, 0);
  EXPECT_FALSE(r.fake->drive(0).demand_velocity == 0);
  EXPECT_NEAR(r.seconds_to_standstill(), 2.0, 0.011);
}

TEST(FakeCia402, LostHeartbeatQuickStopsAtTheCommissionedDeceleration) {
  Cia402Bench b(Cia402Channel::kRpdo, [](CanParams& p) {
    p.quick_stop_decel_mps2 = 5.0;
    p.command_timeout_s = 5.0;  // the drives' command watchdog out of the way
  });
  ASSERT_GE(b.cycles_to_operational(50), 0);
  for (int i = 0; i < 5; ++i) b.cycle(1.0, 1.0);
  ASSERT_EQ(b.fake->drive(0).demand_velocity, 1000);
  // ramp dies: only the drives' clock runs, 10 ms steps.
  while (b.fake->drive(0).state != DriveState::kQuickStop && b.t < 5.0) {
    b.t += 0.01;
    b.fake->step(b.t);
  }
  ASSERT_EQ(b.fake->drive(0).state, DriveState::kQuickStop);
  const double t0 = b.t;
  while (b.fake->drive(0).demand_velocity != 0 && b.t - t0 < 5.0) {
    b.t += 0.01;
    b.fake->step(b.t);
  }
  EXPECT_NEAR(b.t - t0, 0.2, 0.011);  // 1000 units at 5000 units / s^2
}

}  // namespace
}  // namespace ramp::hal
