// CiA 402 wheel feedback, lifecycle and robustness: the statusword state
// machine decode, emergencies and velocity TPDOs, activate / read / write /
// deactivate, drives that stop by themselves when ramp's heartbeat stops,
// the fault-reset policies and link recovery with back-off. Against the fake
// drives over seqpacket sockets, in virtual time.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>

#include "cia402_bench.hpp"
#include "ramp/rt/counter_schema.hpp"

namespace ramp::hal {
namespace {

using cia402::DriveState;

CanFrame frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
  std::uint8_t d[8] = {};
  std::uint8_t n = 0;
  for (std::uint8_t b : bytes) d[n++] = b;
  return make_frame(id, d, n);
}

TEST(Cia402Decode, StatuswordStateMachine) {
  // CiA 402 table 30, with the manufacturer / remote bits set around them.
  EXPECT_EQ(cia402::decode_statusword(0x0000), DriveState::kNotReady);
  EXPECT_EQ(cia402::decode_statusword(0x0250), DriveState::kSwitchOnDisabled);
  EXPECT_EQ(cia402::decode_statusword(0x0231), DriveState::kReadyToSwitchOn);
  EXPECT_EQ(cia402::decode_statusword(0x0233), DriveState::kSwitchedOn);
  EXPECT_EQ(cia402::decode_statusword(0x1637), DriveState::kOperationEnabled);
  EXPECT_EQ(cia402::decode_statusword(0x0217), DriveState::kQuickStop);
  EXPECT_EQ(cia402::decode_statusword(0x021F), DriveState::kFaultReaction);
  EXPECT_EQ(cia402::decode_statusword(0x0218), DriveState::kFault);
  for (DriveState s : {DriveState::kSwitchOnDisabled, DriveState::kReadyToSwitchOn,
                       DriveState::kSwitchedOn, DriveState::kOperationEnabled,
                       DriveState::kQuickStop, DriveState::kFaultReaction, DriveState::kFault}) {
    EXPECT_EQ(cia402::decode_statusword(cia402::statusword_of(s)), s) << cia402::to_string(s);
  }
  EXPECT_STREQ(cia402::error_code_class(0x2310), "current");
  EXPECT_STREQ(cia402::error_code_class(0x8130), "heartbeat or life guard lost");
}

TEST(Cia402Decode, FeedbackFramesAndMalformedOnes) {
  CanParams p;
  const Cia402Layout l = Cia402Layout::from(p);
  Cia402Message m = decode_cia402_frame(frame(0x702, {0x05}), l);
  EXPECT_EQ(m.parts, Cia402Message::kHeartbeat);
  EXPECT_EQ(m.wheel, 1);
  EXPECT_EQ(m.nmt_state, 0x05);
  m = decode_cia402_frame(frame(0x081, {0x10, 0x23, 0x01, 0, 0, 0, 0, 0}), l);
  EXPECT_EQ(m.parts, Cia402Message::kEmergency);
  EXPECT_EQ(m.error_code, 0x2310);
  EXPECT_EQ(m.error_register, 0x01);
  m = decode_cia402_frame(frame(0x281, {0x18, 0xFC, 0xFF, 0xFF}), l);  // -1000
  EXPECT_EQ(m.parts, Cia402Message::kVelocity);
  EXPECT_EQ(m.velocity_counts, -1000);
  m = decode_cia402_frame(frame(0x181, {0x37, 0x02}), l);
  EXPECT_EQ(m.parts, Cia402Message::kStatusword);
  EXPECT_EQ(m.statusword, 0x0237);
  // Short frames for our COB-IDs are rejected, not half-read.
  EXPECT_EQ(decode_cia402_frame(frame(0x281, {0x01, 0x02}), l).parts, Cia402Message::kMalformed);
  EXPECT_EQ(decode_cia402_frame(frame(0x081, {0x10}), l).parts, Cia402Message::kMalformed);
  EXPECT_EQ(decode_cia402_frame(frame(0x701, {}), l).parts, Cia402Message::kMalformed);
  CanFrame rtr = frame(0x181, {});
  rtr.can_id |= CAN_RTR_FLAG;
  EXPECT_EQ(decode_cia402_frame(rtr, l).parts, Cia402Message::kMalformed);
  // Not ours: another node, an extended id.
  EXPECT_EQ(decode_cia402_frame(frame(0x185, {1, 2}), l).parts, 0);
  EXPECT_EQ(decode_cia402_frame(make_frame(0x181, nullptr, 2, true), l).parts, 0);
  // Statusword and velocity in one TPDO (offset 2).
  p.tpdo_velocity_base = p.tpdo_status_base;
  p.tpdo_velocity_offset_B = 2;
  m = decode_cia402_frame(frame(0x182, {0x37, 0x02, 0xE8, 0x03, 0, 0}), Cia402Layout::from(p));
  EXPECT_EQ(m.parts, Cia402Message::kStatusword | Cia402Message::kVelocity);
  EXPECT_EQ(m.velocity_counts, 1000);
}

TEST(Cia402Lifecycle, InactiveUntilActivatedThenMeasuredVelocity) {
  Cia402Bench b;
  // Configured, not activated: the drives come up to NMT operational but
  // never get torque.
  for (int i = 0; i < 30; ++i) b.rw_cycle(1.0, 1.0);
  EXPECT_EQ(b.fb.phase, WheelPhase::kInactive);
  EXPECT_NE(b.fake->drive(0).state, DriveState::kOperationEnabled);
  EXPECT_EQ(b.fake->drive(0).target_velocity, 0);
  b.driver->activate(b.t);
  ASSERT_GE(b.rw_cycles_until(WheelPhase::kOperational, 50), 0);
  for (int i = 0; i < 5; ++i) b.rw_cycle(1.25, 0.75);
  EXPECT_EQ(b.read_io, WheelIo::kOk);
  EXPECT_EQ(b.write_io, WheelIo::kOk);
  ASSERT_TRUE(b.fb.velocity_fresh());
  EXPECT_DOUBLE_EQ(b.fb.left_mps(), 1.25);
  EXPECT_DOUBLE_EQ(b.fb.right_mps(), 0.75);  // invert_right undone
  EXPECT_EQ(b.fb.drives[0].state, DriveState::kOperationEnabled);
  EXPECT_EQ(b.fb.drives[1].nmt_state, cia402::kNmtOperational);
  EXPECT_TRUE(b.fb.drives[1].heartbeat_fresh);
  b.driver->deactivate(b.t);
  for (int i = 0; i < 5; ++i) b.rw_cycle(1.0, 1.0);
  EXPECT_EQ(b.fb.phase, WheelPhase::kInactive);
  EXPECT_EQ(b.fake->drive(0).target_velocity, 0);
  EXPECT_NE(b.fake->drive(0).state, DriveState::kOperationEnabled);
}

TEST(Cia402Lifecycle, StaleVelocityIsNotFresh) {
  Cia402Bench b;
  b.fake->faults().no_velocity = true;
  b.driver->activate(b.t);
  ASSERT_GE(b.rw_cycles_until(WheelPhase::kOperational, 50), 0);
  for (int i = 0; i < 5; ++i) b.rw_cycle(0.5, 0.5);
  EXPECT_FALSE(b.fb.velocity_fresh());
  EXPECT_GT(b.driver->counters().feedback_stale, 0u);
}

TEST(Cia402Heartbeat, BringUpConfiguresConsumerHeartbeatAndAbortOption) {
  Cia402Bench b;
  ASSERT_GE(b.cycles_to_operational(50), 0);
  for (int w = 0; w < 2; ++w) {
    EXPECT_EQ(b.fake->drive(w).consumer_entry, (127u << 16) | 250u);  // master 127, 250 ms
    EXPECT_EQ(b.fake->drive(w).abort_option, 3);                      // quick stop
  }
  EXPECT_GT(b.driver->counters().master_heartbeats, 0u);
}

TEST(Cia402Heartbeat, DrivesQuickStopWhenRampStopsBeatingAndComeBack) {
  Cia402Bench b;
  ASSERT_GE(b.cycles_to_operational(50), 0);
  for (int i = 0; i < 5; ++i) b.cycle(1.0, 1.0);
  ASSERT_EQ(b.fake->drive(0).target_velocity, 1000);
  // ramp dies: nothing more from the host, only the drives' own clock runs.
  const double died_s = b.t;
  double stopped_s = -1.0;
  for (int i = 0; i < 100 && stopped_s < 0; ++i) {
    b.fake->step(b.t);
    if (b.fake->drive(0).state == DriveState::kQuickStop &&
        b.fake->drive(1).state == DriveState::kQuickStop) {
      stopped_s = b.t;
    }
    b.t += kDt;
  }
  ASSERT_GE(stopped_s, 0.0) << "drives never stopped on their own";
  EXPECT_LE(stopped_s - died_s,
            b.p.consumer_heartbeat_timeout_s + b.p.master_heartbeat_period_s + 2 * kDt);
  EXPECT_EQ(b.fake->drive(0).target_velocity, 0);
  EXPECT_EQ(b.fake->drive(1).target_velocity, 0);
  EXPECT_EQ(b.fake->drive(0).master_loss_reactions, 1u);
  // ramp is back (restarted by systemd): quick stop is left, driving resumes.
  EXPECT_GE(b.cycles_to_operational(100), 0);
  EXPECT_GE(b.driver->counters().quick_stops, 1u);
  b.cycle(0.4, 0.4);
  EXPECT_EQ(b.fake->drive(0).target_velocity, 400);
}

// The master heartbeat keeps its configured period whatever the caller's
// tick: the control cycle (here 20 ms, and 50 ms with +-0.5 ms of jitter, in
// virtual time) calls read() and each beat goes out at the first call past
// its deadline, so over 10 s the count is 10 s / period (measuring from the
// previous beat would give one beat per 60 ms, or per 100 ms with jitter).
TEST(Cia402Heartbeat, MasterHeartbeatKeepsItsPeriodOnACoarseTick) {
  for (const double tick_s : {0.02, 0.05}) {
    Cia402Bench b;
    b.driver->activate(b.t);
    ASSERT_GE(b.rw_cycles_until(WheelPhase::kOperational, 100), 0);
    const double period_s = b.p.master_heartbeat_period_s;
    ASSERT_GT(period_s, 0.0);
    const std::uint64_t before = b.driver->counters().master_heartbeats;
    const double start_s = b.t;
    constexpr double kRun_s = 10.0;
    for (int i = 0; b.t - start_s < kRun_s; ++i) {
      b.fake->step(b.t);
      (void)b.driver->read(b.t, b.fb);
      WheelStatus st;
      (void)b.driver->write(0.0, 0.0, b.t, st);
      // Deterministic jitter: early, late, on time.
      const double jitter_s = tick_s == 0.05 ? 0.0005 * ((i % 3) - 1) : 0.0;
      b.t += tick_s + jitter_s;
    }
    const auto beats = static_cast<double>(b.driver->counters().master_heartbeats - before);
    EXPECT_NEAR(beats, kRun_s / period_s, 1.0) << "tick " << tick_s << " s";
  }
}

TEST(Cia402Heartbeat, InconsistentTimeoutsAreRejectedAtConfiguration) {
  CanParams p;
  p.consumer_heartbeat_timeout_s = 0.08;  // < 2 x 50 ms
  std::unique_ptr<FdCanTransport> a, c;
  seqpacket_pair(a, c);
  EXPECT_THROW(Cia402WheelDriver(p, std::move(a)), std::invalid_argument);
  p = CanParams{};
  p.master_node_id = p.left_node_id;
  seqpacket_pair(a, c);
  EXPECT_THROW(Cia402WheelDriver(p, std::move(a)), std::invalid_argument);
}

// A fault with an emergency, then whether the policy clears it.
struct FaultCase {
  Cia402Bench b;
  explicit FaultCase(void (*tweak)(CanParams&)) : b(Cia402Channel::kRpdo, tweak) {
    b.driver->activate(b.t);
  }
  // Faults the left drive; returns whether it was operational again within 40 cycles.
  bool fault_and_watch() {
    b.fake->inject_fault(0, 0x2310);
    bool saw_fault = false;
    for (int i = 0; i < 40; ++i) {
      b.rw_cycle(0.3, 0.3);
      saw_fault |= b.fb.phase == WheelPhase::kFault;
      if (saw_fault && b.fb.phase == WheelPhase::kOperational) return true;
    }
    EXPECT_TRUE(saw_fault);
    return false;
  }
};

TEST(Cia402FaultReset, AutomaticWithALimitedCount) {
  FaultCase f([](CanParams& p) {
    p.fault_reset = FaultResetPolicy::kAutomatic;
    p.fault_reset_max = 1;
  });
  ASSERT_GE(f.b.rw_cycles_until(WheelPhase::kOperational, 50), 0);
  EXPECT_TRUE(f.fault_and_watch());
  EXPECT_EQ(f.b.driver->counters().fault_resets, 1u);
  EXPECT_EQ(f.b.driver->counters().emergencies, 1u);
  EXPECT_FALSE(f.fault_and_watch()) << "a second fault stays: the count is spent";
  EXPECT_EQ(f.b.write_io, WheelIo::kError);
  EXPECT_EQ(f.b.driver->wheel_phase(), WheelPhase::kFault);
  EXPECT_EQ(f.b.driver->counters().fault_resets_refused, 1u);
  EXPECT_EQ(f.b.driver->counters().drive_faults, 2u);
  EXPECT_EQ(f.b.fb.faulted_drive, 0);
  char text[128];
  format_wheel_fault(f.b.fb, f.b.p, text, sizeof text);
  EXPECT_STREQ(text, "left drive (node 1): fault, error 0x2310 (current)");
  EXPECT_FALSE(f.b.driver->request_fault_reset()) << "not the operator's call under this policy";
}

TEST(Cia402FaultReset, NeverMeansTheFaultStays) {
  FaultCase f([](CanParams& p) { p.fault_reset = FaultResetPolicy::kNever; });
  ASSERT_GE(f.b.rw_cycles_until(WheelPhase::kOperational, 50), 0);
  EXPECT_FALSE(f.fault_and_watch());
  EXPECT_EQ(f.b.driver->counters().fault_resets, 0u);
  EXPECT_EQ(f.b.fake->drive(0).state, DriveState::kFault);
}

TEST(Cia402FaultReset, OperatorRequestClearsIt) {
  FaultCase f([](CanParams& p) { p.fault_reset = FaultResetPolicy::kOperator; });
  ASSERT_GE(f.b.rw_cycles_until(WheelPhase::kOperational, 50), 0);
  EXPECT_FALSE(f.fault_and_watch());
  EXPECT_EQ(f.b.fake->drive(0).state, DriveState::kFault);
  EXPECT_TRUE(f.b.driver->request_fault_reset());
  EXPECT_GE(f.b.rw_cycles_until(WheelPhase::kOperational, 50), 0);
  EXPECT_EQ(f.b.driver->counters().fault_resets, 1u);
  EXPECT_EQ(f.b.fb.drives[0].error_code, 0);  // the drive's "error reset" emergency
}

TEST(LinkRecovery, BackOffDoublesToTheMaximumAndResetsWhenUp) {
  LinkRecovery l(0.2, 0.5);
  l.lost(0.0);
  EXPECT_TRUE(l.down());
  EXPECT_FALSE(l.retry_due(0.1));
  EXPECT_TRUE(l.retry_due(0.2));
  l.retry_failed(0.2);
  EXPECT_DOUBLE_EQ(l.backoff_s(), 0.4);
  EXPECT_FALSE(l.retry_due(0.5));
  l.retry_failed(0.6);
  EXPECT_DOUBLE_EQ(l.backoff_s(), 0.5);  // capped
  l.retrying();
  EXPECT_FALSE(l.down());
  l.up();
  EXPECT_DOUBLE_EQ(l.backoff_s(), 0.2);
  for (int i = 1; i < LinkRecovery::kSendFailuresForLoss; ++i) EXPECT_FALSE(l.send_failed());
  EXPECT_TRUE(l.send_failed());
  l.send_ok();
  EXPECT_FALSE(l.send_failed());
}

TEST(Cia402Recovery, SilentBusBacksOffAndRecovers) {
  Cia402Bench b(Cia402Channel::kRpdo, [](CanParams& p) {
    p.recovery_backoff_min_s = 0.2;
    p.recovery_backoff_max_s = 0.8;
  });
  b.driver->activate(b.t);
  ASSERT_GE(b.rw_cycles_until(WheelPhase::kOperational, 50), 0);
  b.fake->faults().silent = true;
  ASSERT_GE(b.rw_cycles_until(WheelPhase::kRecovering, 100), 0);
  EXPECT_EQ(b.read_io, WheelIo::kDeactivate);
  EXPECT_EQ(b.driver->wheel_phase(), WheelPhase::kRecovering);
  for (int i = 0; i < 150; ++i) b.rw_cycle(0.5, 0.5);  // 3 s of silence: several retries
  const auto& c = b.driver->counters();
  EXPECT_GE(c.link_losses, 2u);
  EXPECT_GE(c.link_retries, 2u);
  EXPECT_LE(c.link_retries, 8u) << "retries back off instead of hammering the bus";
  b.fake->faults().silent = false;
  EXPECT_GE(b.rw_cycles_until(WheelPhase::kOperational, 100), 0);
}

// A transport whose sends always fail (a controller whose queue never drains).
class RefusingTransport final : public CanTransport {
 public:
  CanIo send(const CanFrame&) noexcept override {
    ++counters_.tx_errors;
    return CanIo::kError;
  }
  CanIo receive(CanFrame&) noexcept override { return CanIo::kWouldBlock; }
  const CanTransportCounters& counters() const noexcept override { return counters_; }

 private:
  CanTransportCounters counters_;
};

TEST(Cia402Recovery, SendsFailingInARowIsALostLink) {
  CanParams p;
  Cia402WheelDriver d(p, std::make_unique<RefusingTransport>());
  d.activate(0.0);
  WheelFeedback fb;
  WheelStatus st;
  WheelIo io = WheelIo::kOk;
  for (int i = 0; i < 20; ++i) {
    d.read(i * kDt, fb);
    io = d.write(0.5, 0.5, i * kDt, st);
  }
  EXPECT_EQ(io, WheelIo::kDeactivate);
  EXPECT_FALSE(st.sent);
  EXPECT_GE(d.counters().link_losses, 1u);
  EXPECT_GE(d.counters().send_failures, 10u);
  // Up, 3 frames a cycle would be 60 refusals; down, it waits out the back-off.
  EXPECT_LT(d.counters().send_failures, 40u);
}

TEST(Cia402Recovery, StartWithoutPeerWaitsThenBusGoneAndBack) {
  CanParams p;
  p.transport = CanTransportKind::kSeqpacket;
  p.socket_path = ::testing::TempDir() + "/ramp-can-recovery.sock";
  p.recovery_backoff_min_s = 0.05;
  p.recovery_backoff_max_s = 0.1;
  ::unlink(p.socket_path.c_str());
  auto driver = make_wheel_driver(p);  // nobody listening: no exception
  driver->activate(0.0);
  WheelFeedback fb;
  WheelStatus st;
  double t = 0.0;
  EXPECT_EQ(driver->read(t, fb), WheelIo::kDeactivate);
  EXPECT_EQ(fb.phase, WheelPhase::kRecovering);
  // The fake drives appear; each accept takes one connect from the driver's retries.
  auto run_until = [&](std::unique_ptr<FakeCia402Drives>& fake, WheelPhase want) {
    for (int i = 0; i < 5000; ++i) {  // generous: real time passes for the accept thread
      if (fake) fake->step(t);
      driver->read(t, fb);
      driver->write(0.5, 0.5, t, st);
      if (fake) fake->step(t);
      t += kDt;
      if (fb.phase == want) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return false;
  };
  for (int round = 0; round < 2; ++round) {
    std::unique_ptr<FdCanTransport> server;
    std::thread accept([&] {
      try {
        server = accept_seqpacket(p.socket_path, 20.0);
      } catch (const std::exception&) {  // the assertion below reports it
      }
    });
    std::unique_ptr<FakeCia402Drives> none;
    const bool connected = run_until(none, WheelPhase::kBringUp);  // the driver's retry got in
    accept.join();
    ASSERT_TRUE(connected && server) << "round " << round;
    auto fake = std::make_unique<FakeCia402Drives>(p, std::move(server));
    ASSERT_TRUE(run_until(fake, WheelPhase::kOperational)) << "round " << round;
    fake.reset();  // bus gone (peer closed)
    std::unique_ptr<FakeCia402Drives> gone;
    ASSERT_TRUE(run_until(gone, WheelPhase::kRecovering)) << "round " << round;
  }
  const auto& c = driver->counters();
  EXPECT_EQ(c.link_losses, 3u);  // start without peer, then two peers gone
  EXPECT_GE(c.link_retries, 2u);
  char text[1024];
  rt::format_counters(c, text, sizeof text, {.prefix = "can", .separator = ' ', .skip_zero = true});
  EXPECT_NE(std::string(text).find("can.link_losses=3"), std::string::npos) << text;
  ASSERT_NE(driver->transport_counters(), nullptr);
  rt::format_counters(*driver->transport_counters(), text, sizeof text,
                      {.prefix = "can.bus", .separator = ' ', .skip_zero = true});
  EXPECT_NE(std::string(text).find("can.bus.reopens=2"), std::string::npos) << text;
}

}  // namespace
}  // namespace ramp::hal
