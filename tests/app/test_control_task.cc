// The control cycle's decisions: plan when every input is fresh, otherwise a
// controlled stop with the reason; bad inputs counted and rejected.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "app/runtime/control_task.hpp"
#include "app/runtime/pose_provider.hpp"
#include "control_rig.hpp"
#include "ramp/rt/allocation_counter.hpp"
#include "ramp/rt/monotonic_clock.hpp"

namespace ramp::app {
namespace {

class ControlTaskTest : public ::testing::Test {
 protected:
  ControlTaskTest() {
    settings_ = default_settings();
    settings_.planner.samples = 64;
    settings_.planner.threads = 1;
    planner_ =
        std::make_unique<core::Planner>(settings_.planner, settings_.vehicle, settings_.risk);
    make_task();
  }

  // A task on fresh channels, the test holding the other end of each.
  void make_task(bool rollouts = false) { rig_.build(settings_, *planner_, rollouts); }

  // Odometry as the input gate would push it: increasing stamps, received now.
  PushStatus publish_pose(double x, double y, double yaw) {
    OdomSample s;
    stamp_s_ += 0.05;
    s.stamp_s = stamp_s_;
    s.received_ns = rt::monotonic_now_ns();
    s.pose = planar_pose(x, y, yaw);
    return peer_.poses.push(s);
  }
  void publish_goal(double x, double y) {
    peer_.goal.back() = {x, y};
    peer_.goal.publish();
  }
  void publish_map() { peer_.map.publish(); }
  void cycle(std::int64_t now_ns) { rig_.cycle(now_ns); }
  DriveState state() const { return task_->status().state.load(); }
  // A parked robot with a goal 15 m ahead, a free map and a fresh scan: the
  // next cycle drives. Returns the scan's time.
  std::int64_t park_with_goal() {
    peer_.static_pose.store(true);
    publish_pose(0, 0, 0);
    publish_goal(15, 0);
    publish_map();
    const std::int64_t t0 = rt::monotonic_now_ns();
    peer_.last_scan_ns.store(t0);
    return t0;
  }
  // park_with_goal(), then `cycles` cycles 1 ms apart: driving, the wheels
  // turning at `moving`. Returns the scan's time.
  std::int64_t drive_from_park(int cycles, WheelSpeeds& moving) {
    const std::int64_t t0 = park_with_goal();
    for (int i = 0; i < cycles; ++i) cycle(t0 + i * 1'000'000);
    EXPECT_EQ(state(), DriveState::kDriving);
    moving = {wheels_.last_left, wheels_.last_right};
    EXPECT_GT(std::abs(moving.left_mps) + std::abs(moving.right_mps), 0.0);
    return t0;
  }

  Settings settings_;
  std::unique_ptr<core::Planner> planner_;
  ControlRig rig_;
  ControlRig::Peer& peer_ = rig_.peer;
  double stamp_s_ = 0.0;
  FakeWheels& wheels_ = rig_.wheels;
  ArmRequests& arm_ = rig_.arm;
  std::unique_ptr<ControlTask>& task_ = rig_.task;
};

TEST_F(ControlTaskTest, IdleWithoutGoal) {
  cycle(rt::monotonic_now_ns());
  EXPECT_EQ(state(), DriveState::kNoGoal);
  EXPECT_EQ(wheels_.calls, 1) << "the wheels hear zero every cycle, not silence";
  EXPECT_EQ(wheels_.last_left, 0.0);
}

TEST_F(ControlTaskTest, PlansWhenEveryInputIsFreshThenStopsWhenLidarGoesStale) {
  const std::int64_t t0 = rt::monotonic_now_ns();
  peer_.static_pose.store(true);  // a parked robot: only the LiDAR can go stale here
  publish_pose(0, 0, 0);
  publish_goal(15, 0);
  publish_map();
  peer_.last_scan_ns.store(t0);
  for (int i = 0; i < 20; ++i) cycle(t0 + i * 50'000'000);
  // 20 cycles of 50 ms, but the last scan is 1 s old > lidar_timeout_s (0.5 s).
  EXPECT_EQ(state(), DriveState::kNoLidar);
  EXPECT_GT(task_->status().plans.load(), 0u);
  EXPECT_GE(task_->status().stops_commanded.load(), 1u);

  // Driving again with a fresh scan (and the map made of it): the planner
  // accelerates towards the goal.
  peer_.last_scan_ns.store(t0 + 20 * 50'000'000);
  publish_map();
  publish_pose(0, 0, 0);
  cycle(t0 + 20 * 50'000'000);
  EXPECT_EQ(state(), DriveState::kDriving);
  const double v = 0.5 * (wheels_.last_left + wheels_.last_right);
  EXPECT_TRUE(std::isfinite(v));
}

TEST_F(ControlTaskTest, StaleOdometryBringsAControlledStop) {
  const std::int64_t t0 = rt::monotonic_now_ns();
  publish_pose(0, 0, 0);
  publish_goal(15, 0);
  publish_map();
  peer_.last_scan_ns.store(t0);
  cycle(t0);
  ASSERT_EQ(state(), DriveState::kDriving);
  // No new pose for longer than pose_timeout_s: stop, decelerating at the limit.
  const std::int64_t later =
      t0 + static_cast<std::int64_t>((settings_.watchdog.pose_timeout_s + 0.05) * 1e9);
  peer_.last_scan_ns.store(later);
  const double before = std::abs(wheels_.last_left) + std::abs(wheels_.last_right);
  cycle(later);
  EXPECT_EQ(state(), DriveState::kNoPose);
  const double after = std::abs(wheels_.last_left) + std::abs(wheels_.last_right);
  EXPECT_LE(after, before);
  EXPECT_STREQ(drive_state_name(state()), "stopping: odometry stale");
}

// watchdog.odom_jump_m: a pose 1 m from the previous one of a robot that
// barely moves is a jump: controlled stop, "odometry jump", counted. After
// watchdog.odom_jump_resume_s of consistent odometry the map is asked to be
// cleared, and the robot drives on only on a map built after that clear.
TEST_F(ControlTaskTest, OdometryJumpStopsThenDrivesOnAClearedMap) {
  const auto now = [this] {
    const std::int64_t t = rt::monotonic_now_ns();
    peer_.last_scan_ns.store(t);
    return t;
  };
  publish_pose(0, 0, 0);
  publish_goal(15, 0);
  publish_map();
  cycle(now());
  ASSERT_EQ(state(), DriveState::kDriving);
#if RAMP_COUNTS_ALLOCATIONS
  const rt::AllocationScope scope;
#endif
  const double before = std::abs(wheels_.last_left) + std::abs(wheels_.last_right);
  publish_pose(0, 1.0, 0);
  cycle(now());
  EXPECT_EQ(state(), DriveState::kOdomJump);
  EXPECT_STREQ(drive_state_name(state()), "stopping: odometry jump");
  EXPECT_EQ(task_->status().odom_jumps.load(), 1u);
  EXPECT_LE(std::abs(wheels_.last_left) + std::abs(wheels_.last_right), before + 1e-12);
  // 0.05 s a sample: the hold lasts until 0.5 s of them (10) are consistent.
  for (int i = 1; i < 10; ++i) {
    publish_pose(0, 1.0, 0);
    cycle(now());
    ASSERT_EQ(state(), DriveState::kOdomJump) << i;
  }
  EXPECT_EQ(peer_.map_clears.load(), 0u);
  publish_pose(0, 1.0, 0);
  cycle(now());
  EXPECT_EQ(peer_.map_clears.load(), 1u) << "released: the mapper is asked to clear";
  EXPECT_EQ(task_->status().odom_jump_resumes.load(), 1u);
  EXPECT_EQ(state(), DriveState::kOdomJump) << "the map from before the jump is not used";
  publish_map();  // a map the mapper made before it saw the request
  cycle(now());
  EXPECT_EQ(state(), DriveState::kOdomJump);
  peer_.map.back().clears = 1;  // the mapper's answer: built after the clear
  publish_map();
  cycle(now());
  EXPECT_EQ(state(), DriveState::kDriving);
  EXPECT_EQ(task_->status().odom_jumps.load(), 1u);
#if RAMP_COUNTS_ALLOCATIONS
  EXPECT_EQ(scope.count(), 0u);
#endif
}

TEST_F(ControlTaskTest, NonFinitePoseIsRejectedAndCounted) {
  publish_goal(15, 0);
  publish_map();
  peer_.last_scan_ns.store(rt::monotonic_now_ns());
  // The pose history refuses it at the input (the gate counts it): the
  // control cycle never sees a NaN pose and stops for want of odometry.
  EXPECT_EQ(publish_pose(NAN, 0, 0), PushStatus::kNonFinite);
  cycle(rt::monotonic_now_ns());
  EXPECT_EQ(state(), DriveState::kNoPose);
  EXPECT_TRUE(std::isfinite(wheels_.last_left));
}

TEST_F(ControlTaskTest, DeadCanStopsPlanning) {
  publish_pose(0, 0, 0);
  publish_goal(15, 0);
  publish_map();
  peer_.last_scan_ns.store(rt::monotonic_now_ns());
  wheels_.phase_ = hal::WheelPhase::kFault;
  cycle(rt::monotonic_now_ns());
  EXPECT_EQ(state(), DriveState::kDriveFault);
  EXPECT_EQ(task_->status().plans.load(), 0u);
}

TEST_F(ControlTaskTest, PlansFromMeasuredWheelSpeedsWhenFeedbackIsFresh) {
  const std::int64_t t0 = park_with_goal();
  auto& d = wheels_.feedback_.drives;
  d[0].velocity_mps = 1.25;
  d[1].velocity_mps = 0.75;
  d[0].velocity_fresh = d[1].velocity_fresh = true;
  cycle(t0);
  ASSERT_EQ(state(), DriveState::kDriving);
  // The rollouts start from what the wheels do (the last command was 0).
  EXPECT_FLOAT_EQ(planner_->trajectory().points[0].v_left_mps, 1.25f);
  EXPECT_FLOAT_EQ(planner_->trajectory().points[0].v_right_mps, 0.75f);
  EXPECT_EQ(task_->status().feedback_used.load(), 1u);
  // Stale feedback: from the last command instead.
  const double left_cmd = wheels_.last_left, right_cmd = wheels_.last_right;
  d[1].velocity_fresh = false;
  cycle(t0 + 1'000'000);
  EXPECT_EQ(task_->status().feedback_missing.load(), 1u);
  EXPECT_FLOAT_EQ(planner_->trajectory().points[0].v_left_mps, static_cast<float>(left_cmd));
  EXPECT_FLOAT_EQ(planner_->trajectory().points[0].v_right_mps, static_cast<float>(right_cmd));
}

TEST_F(ControlTaskTest, DriveFaultStopsAtTheStopDecelerationAndNamesTheDrive) {
  const std::int64_t t0 = park_with_goal();
  for (int i = 0; i < 10; ++i) cycle(t0 + i * 1'000'000);
  ASSERT_EQ(state(), DriveState::kDriving);
  const WheelSpeeds before{wheels_.last_left, wheels_.last_right};
  wheels_.phase_ = hal::WheelPhase::kFault;
  auto& fb = wheels_.feedback_;
  fb.faulted_drive = 0;
  fb.drives[0].state = hal::cia402::DriveState::kFault;
  fb.drives[0].error_code = 0x2310;
  fb.drives[0].heartbeat_fresh = true;
  cycle(t0 + 10'000'000);
  EXPECT_EQ(state(), DriveState::kDriveFault);
  const WheelSpeeds want = controlled_stop_step(before, settings_.watchdog.stop_decel_mps2,
                                                1.0 / settings_.planner.rate_hz);
  EXPECT_DOUBLE_EQ(wheels_.last_left, want.left_mps);
  EXPECT_DOUBLE_EQ(wheels_.last_right, want.right_mps);
  char text[128];
  hal::format_wheel_fault(task_->status().wheels.feedback(), settings_.can, text, sizeof text);
  EXPECT_STREQ(text, "left drive (node 1): fault, error 0x2310 (current)");
}

TEST_F(ControlTaskTest, WaitsForDrivesThatNeverCameUpAndRetriesALostLink) {
  const std::int64_t t0 = park_with_goal();
  wheels_.phase_ = hal::WheelPhase::kRecovering;  // no peer yet
  cycle(t0);
  EXPECT_EQ(state(), DriveState::kCanStarting);
  wheels_.phase_ = hal::WheelPhase::kOperational;
  cycle(t0 + 1'000'000);
  EXPECT_EQ(state(), DriveState::kDriving);
  wheels_.phase_ = hal::WheelPhase::kRecovering;  // up once, then lost
  cycle(t0 + 2'000'000);
  EXPECT_EQ(state(), DriveState::kCanDown);
  EXPECT_EQ(task_->status().can_down_cycles.load(), 2u);
}

// README: an infeasible plan brakes at the wheel acceleration limit, the
// deceleration the planner's stop constraint assumes (a stale input stops at
// the gentler watchdog.stop_decel_mps2).
TEST_F(ControlTaskTest, InfeasiblePlanBrakesAtTheWheelLimit) {
  WheelSpeeds before;
  const std::int64_t t0 = drive_from_park(20, before);
  // Walls everywhere: every rollout collides.
  auto& m = peer_.map.back();
  std::fill(m.state.begin(), m.state.end(), core::CellState::kOccupied);
  publish_map();
  cycle(t0 + 20'000'000);
  ASSERT_EQ(state(), DriveState::kPlanInfeasible);
  ASSERT_NE(settings_.vehicle.brake_decel_mps2(), settings_.watchdog.stop_decel_mps2);
  const WheelSpeeds want = controlled_stop_step(before, settings_.vehicle.brake_decel_mps2(),
                                                1.0 / settings_.planner.rate_hz);
  EXPECT_DOUBLE_EQ(wheels_.last_left, want.left_mps);
  EXPECT_DOUBLE_EQ(wheels_.last_right, want.right_mps);
}

TEST_F(ControlTaskTest, GoalExpiresAfterTheGoalTimeout) {
  settings_.watchdog.goal_timeout_s = 1.0;
  make_task();
  const std::int64_t t0 = park_with_goal();
  cycle(t0);
  EXPECT_EQ(state(), DriveState::kDriving);
  peer_.last_scan_ns.store(t0 + 1'100'000'000);
  cycle(t0 + 1'100'000'000);
  EXPECT_EQ(state(), DriveState::kGoalExpired);
  EXPECT_EQ(task_->status().goals_expired.load(), 1u);
  publish_goal(15, 0);  // a new goal drives again
  publish_map();
  cycle(t0 + 1'150'000'000);
  EXPECT_EQ(state(), DriveState::kDriving);
}

// The map's age is watched like the LiDAR's: slices keep arriving but the
// mapper publishes nothing (stalled), so the robot stops and says why; the
// next map drives on.
TEST_F(ControlTaskTest, AStalledMapperBringsAControlledStopWithItsReason) {
  WheelSpeeds before;
  const std::int64_t t0 = drive_from_park(10, before);
  const std::int64_t later =
      t0 + static_cast<std::int64_t>((settings_.watchdog.map_timeout_s + 0.05) * 1e9);
  peer_.last_scan_ns.store(later);  // the LiDAR is fresh
  cycle(later);
  EXPECT_EQ(state(), DriveState::kMapStale);
  EXPECT_STREQ(drive_state_name(state()), "stopping: map stale (mapper stalled)");
  EXPECT_EQ(task_->status().map_stale_cycles.load(), 1u);
  const WheelSpeeds want = controlled_stop_step(before, settings_.watchdog.stop_decel_mps2,
                                                1.0 / settings_.planner.rate_hz);
  EXPECT_DOUBLE_EQ(wheels_.last_left, want.left_mps);
  EXPECT_DOUBLE_EQ(wheels_.last_right, want.right_mps);
  publish_map();
  cycle(later + 1'000'000);
  EXPECT_EQ(state(), DriveState::kDriving);
}

TEST_F(ControlTaskTest, GoalReachedStops) {
  publish_pose(10, 0, 0);
  publish_goal(10.2, 0);
  publish_map();
  peer_.last_scan_ns.store(rt::monotonic_now_ns());
  cycle(rt::monotonic_now_ns());
  EXPECT_EQ(state(), DriveState::kGoalReached);
}

// The telemetry hand-off: every cycle copies a snapshot (with the whole
// plan when it planned) into the telemetry slot, allocating nothing. The time
// outside the planner is printed (not asserted): it bounds the hand-off cost.
TEST_F(ControlTaskTest, TelemetrySnapshotCarriesThePlanAndAllocatesNothing) {
  const std::int64_t t0 = rt::monotonic_now_ns();
  peer_.static_pose.store(true);
  publish_pose(0, 0, 0);
  publish_goal(15, 0);
  publish_map();
  peer_.last_scan_ns.store(t0);
  cycle(t0);  // warm-up
  std::int64_t outside_plan_ns = 0;
  constexpr int kCycles = 200;
#if RAMP_COUNTS_ALLOCATIONS
  const rt::AllocationScope scope;
#endif
  for (int i = 1; i <= kCycles; ++i) {
    const std::int64_t a = rt::monotonic_now_ns();
    cycle(t0 + i * 1'000'000);  // 1 ms apart: every input stays fresh
    outside_plan_ns += rt::monotonic_now_ns() - a - task_->status().plan.last();
  }
#if RAMP_COUNTS_ALLOCATIONS
  EXPECT_EQ(scope.count(), 0u);
#endif
  ASSERT_TRUE(peer_.telemetry.try_take());
  const ControlSnapshot& snap = peer_.telemetry.front();
  EXPECT_EQ(snap.state, DriveState::kDriving);
  EXPECT_EQ(snap.cycle, static_cast<std::uint64_t>(kCycles + 1));
  EXPECT_EQ(snap.plan_steps, planner_->trajectory().points.size());
  EXPECT_EQ(snap.plan_status, 0);
  EXPECT_DOUBLE_EQ(snap.plan[1].x_m, planner_->trajectory().points[1].x_m);
  std::printf(
      "control cycle outside the planner (input checks + stop logic + snapshot of %u "
      "steps): mean %.2f us over %d cycles\n",
      snap.plan_steps, outside_plan_ns / 1e3 / kCycles, kCycles);
}

// dds.rollouts_*: the control cycle copies a decimated set of the sampled
// rollouts into its mailbox slot at the configured rate, without allocating.
TEST_F(ControlTaskTest, RolloutsHandOffStartsAtTheRobotAndAllocatesNothing) {
  settings_.dds.rollouts_rate_hz = 20.0;
  settings_.dds.rollouts_count = 8;
  settings_.dds.rollouts_step_stride = 10;
  make_task(true);
  const std::int64_t t0 = park_with_goal();
  publish_pose(2.0, 1.0, 0.3);  // the static pose is the newest sample
  cycle(t0);                    // warm-up: the first plan
  ASSERT_TRUE(peer_.rollouts.try_take());
  constexpr int kCycles = 5;
#if RAMP_COUNTS_ALLOCATIONS
  const rt::AllocationScope scope;
#endif
  for (int i = 1; i <= kCycles; ++i) cycle(t0 + i * 50'000'000);  // one period apart
#if RAMP_COUNTS_ALLOCATIONS
  EXPECT_EQ(scope.count(), 0u);
#endif
  EXPECT_EQ(peer_.rollouts.published(), static_cast<std::uint64_t>(kCycles + 1));
  ASSERT_TRUE(peer_.rollouts.try_take());
  const RolloutSnapshot& r = peer_.rollouts.front();
  const int per = planner_->steps() / 10 + 1;
  EXPECT_EQ(r.cycle, static_cast<std::uint64_t>(kCycles + 1));
  ASSERT_EQ(r.points_per_rollout, per);
  ASSERT_EQ(r.count, 8u * static_cast<std::size_t>(per));
  std::uint32_t last_k = 0;
  for (std::size_t j = 0; j < 8; ++j) {
    const core::RolloutPoint* q = r.points.data() + j * static_cast<std::size_t>(per);
    EXPECT_NEAR(q[0].x_m, 2.0f, 1e-5f);
    EXPECT_NEAR(q[0].y_m, 1.0f, 1e-5f);
    if (j > 0) EXPECT_GT(q[0].rollout, last_k);  // distinct samples, in order
    last_k = q[0].rollout;
    for (int i = 0; i < per; ++i) {
      EXPECT_EQ(q[i].rollout, q[0].rollout);
      EXPECT_TRUE(std::isfinite(q[i].x_m) && std::isfinite(q[i].y_m));
    }
  }
}

// The wheel driver faults end to end through the cycle (the driver's side
// of each is injected over the fake CAN drives in tests/hal/test_can_faults.cc).
// A parked robot driving in virtual time at 20 Hz, every input kept fresh.
class ControlFaultTest : public ControlTaskTest {
 protected:
  void SetUp() override {
    t_ = park_with_goal();
    for (int i = 0; i < 5; ++i) step();
    ASSERT_EQ(state(), DriveState::kDriving);
  }
  void step(std::uint16_t faults = hal::kWheelFaultNone) {
    t_ += 50'000'000;
    peer_.last_scan_ns.store(t_);
    publish_map();
    wheels_.feedback_.faults = faults;
    cycle(t_);
  }
  WheelSpeeds sent() const { return {wheels_.last_left, wheels_.last_right}; }
  std::int64_t t_ = 0;
};

TEST_F(ControlFaultTest, ABusOffThatRecoversAtOnceStillStopsThenClearsByItself) {
  const WheelSpeeds before = sent();
  step(hal::kWheelFaultBusOff);  // one cycle of bus-off, frames flowing again right after
  EXPECT_EQ(state(), DriveState::kCanBusOff);
  EXPECT_STREQ(drive_state_name(state()), "stopping: CAN bus-off");
  const WheelSpeeds want = controlled_stop_step(before, settings_.watchdog.stop_decel_mps2,
                                                1.0 / settings_.planner.rate_hz);
  EXPECT_DOUBLE_EQ(wheels_.last_left, want.left_mps);
  EXPECT_DOUBLE_EQ(wheels_.last_right, want.right_mps);
  EXPECT_EQ(task_->status().drive_fault_episodes[drive_fault_index(DriveFault::kBusOff)].load(),
            1u);
  // Held for watchdog.fault_clear_s after the cause went, then driving again.
  const int hold = static_cast<int>(settings_.watchdog.fault_clear_s * settings_.planner.rate_hz);
  for (int i = 0; i < hold; ++i) {
    step();
    ASSERT_EQ(state(), DriveState::kCanBusOff) << i;
  }
  step();
  EXPECT_EQ(state(), DriveState::kDriving);
  EXPECT_FALSE(task_->status().fault_latched.load());
}

// Every fault the driver reports, through the cycle: the stop with its
// reason, then the recovery rule (clears by itself, or needs a re-arm).
TEST_F(ControlFaultTest, EveryDriverReportedFaultStopsWithItsReasonAndRecoversByItsRule) {
  const int hold = static_cast<int>(settings_.watchdog.fault_clear_s * settings_.planner.rate_hz);
  for (const DriveFaultInfo& f : kDriveFaults) {
    if (f.wheel_bits == 0) continue;  // found by the cycle itself (speeds, repeats)
    step(f.wheel_bits);
    EXPECT_EQ(state(), f.state) << f.counter;
    EXPECT_STREQ(drive_state_name(state()), drive_state_name(f.state));
    for (int i = 0; i <= hold; ++i) step();
    EXPECT_EQ(state(), f.latched ? f.state : DriveState::kDriving) << f.counter;
    if (f.latched) {
      arm_.request();
      step();
      EXPECT_EQ(state(), DriveState::kDriving) << f.counter;
    }
    EXPECT_EQ(task_->status().drive_fault_episodes[drive_fault_index(f.fault)].load(), 1u);
  }
}

TEST_F(ControlFaultTest, MeasuredWheelSpeedsBeyondTheLimitOrFarFromTheCommandStop) {
  auto& d = wheels_.feedback_.drives;
  d[0].velocity_fresh = d[1].velocity_fresh = true;
  d[0].velocity_mps = d[1].velocity_mps =
      settings_.vehicle.max_wheel_speed_mps + settings_.watchdog.wheel_speed_margin_mps + 0.1;
  step();
  EXPECT_EQ(state(), DriveState::kWheelSpeedBeyondLimit);
  d[0].velocity_mps = d[1].velocity_mps = 0.0;
  const int hold = static_cast<int>(settings_.watchdog.fault_clear_s * settings_.planner.rate_hz);
  for (int i = 0; i <= hold; ++i) step();
  EXPECT_EQ(state(), DriveState::kDriving) << "cleared by itself once the speed is plausible";
}

// The planner starts from the measured speeds, so a command leads them by at
// most one cycle's acceleration (0.15 m/s here): a tolerance below that shows
// a drive that stands while told to move.
TEST_F(ControlFaultTest, AWheelThatDoesNotFollowItsCommandStopsAfterTheMismatchTime) {
  settings_.watchdog.wheel_mismatch_mps = 0.05;
  settings_.watchdog.wheel_mismatch_s = 0.2;
  make_task();
  t_ = park_with_goal();
  auto& d = wheels_.feedback_.drives;
  d[0].velocity_fresh = d[1].velocity_fresh = true;  // standing: 0 m/s measured
  int tripped = -1;
  for (int i = 0; i < 20 && tripped < 0; ++i) {
    step();
    if (state() == DriveState::kWheelSpeedFarFromCommand) tripped = i;
  }
  EXPECT_GE(tripped, 4) << "0.2 s of mismatch first";
  EXPECT_LE(tripped, 6);
  EXPECT_STREQ(drive_state_name(state()), "stopping: wheel speed far from the command");
  // The stop brings the command to the measured 0: cleared after the hold.
  int cleared = -1;
  const int hold = static_cast<int>(settings_.watchdog.fault_clear_s * settings_.planner.rate_hz);
  for (int i = 0; i < hold + 5 && cleared < 0; ++i) {
    step();
    if (state() == DriveState::kDriving) cleared = i;
  }
  EXPECT_GE(cleared, hold - 2);
}

TEST_F(ControlFaultTest, AForeignMasterLatchesUntilReArmed) {
#if RAMP_COUNTS_ALLOCATIONS
  const rt::AllocationScope scope;
#endif
  step(hal::kWheelFaultForeignMaster);
  EXPECT_EQ(state(), DriveState::kForeignMaster);
  for (int i = 0; i < 100; ++i) step();  // 5 s without the other master: still stopped
  EXPECT_EQ(state(), DriveState::kForeignMaster);
  EXPECT_TRUE(task_->status().fault_latched.load());
  EXPECT_EQ(sent().left_mps, 0.0);
  EXPECT_EQ(sent().right_mps, 0.0);
  arm_.request();  // ramp/arm or SIGUSR1
  step();
  EXPECT_EQ(state(), DriveState::kDriving);
  EXPECT_EQ(task_->status().rearms.load(), 1u);
  EXPECT_FALSE(task_->status().fault_latched.load());
#if RAMP_COUNTS_ALLOCATIONS
  EXPECT_EQ(scope.count(), 0u) << "faults, latches and re-arms allocate nothing";
#endif
}

TEST_F(ControlFaultTest, ReArmWhileTheCauseLastsLatchesAgain) {
  step(hal::kWheelFaultForeignMaster);
  arm_.request();
  step(hal::kWheelFaultForeignMaster);
  EXPECT_EQ(state(), DriveState::kForeignMaster);
  EXPECT_TRUE(task_->status().fault_latched.load());
}

TEST_F(ControlFaultTest, ADriveErrorResultStopsEvenInPhaseOperational) {
  // The driver's WheelIo is acted on, not only its phase.
  wheels_.phase_ = hal::WheelPhase::kFault;
  step();
  EXPECT_EQ(state(), DriveState::kDriveFault);
  EXPECT_GT(task_->status().wheel_io_errors.load(), 0u);
}

TEST_F(ControlFaultTest, ShutdownRampsDownAtTheStopDecelerationThenReportsIt) {
  const WheelSpeeds before = sent();
  ASSERT_GT(std::abs(before.left_mps) + std::abs(before.right_mps), 0.0);
  task_->request_shutdown();
  WheelSpeeds want = before;
  for (int i = 0; i < 200 && !task_->ramped_down(); ++i) {
    step();
    ASSERT_EQ(state(), DriveState::kShutdown);
    want = controlled_stop_step(want, settings_.watchdog.stop_decel_mps2,
                                1.0 / settings_.planner.rate_hz);
    ASSERT_DOUBLE_EQ(wheels_.last_left, want.left_mps) << i;
  }
  EXPECT_TRUE(task_->ramped_down());
  EXPECT_EQ(sent().left_mps, 0.0);
  EXPECT_STREQ(drive_state_name(state()), "stopped: shutdown");
}

TEST(ControlledStop, RampsToZeroAtTheDecelerationLimit) {
  WheelSpeeds w{2.0, -1.0};
  w = controlled_stop_step(w, 2.0, 0.05);
  EXPECT_DOUBLE_EQ(w.left_mps, 1.9);  // the faster side at the limit
  EXPECT_DOUBLE_EQ(w.right_mps, -0.95);
  for (int i = 0; i < 100; ++i) w = controlled_stop_step(w, 2.0, 0.05);
  EXPECT_EQ(w.left_mps, 0.0);
  EXPECT_EQ(w.right_mps, 0.0);
  w = controlled_stop_step({NAN, INFINITY}, 2.0, 0.05);
  EXPECT_EQ(w.left_mps, 0.0);
  EXPECT_EQ(w.right_mps, 0.0);
}

// A stop from a curve keeps the curve and both sides stop in the same step:
// no pivot at the end (the robot on hill30's slope turned 10 deg standing).
TEST(ControlledStop, KeepsTheCurvatureAndStopsBothSidesTogether) {
  WheelSpeeds w{3.87, 1.56};  // from the trace on the foot of hill30
  const double ratio = w.right_mps / w.left_mps;
  int steps = 0;
  while ((w.left_mps != 0.0 || w.right_mps != 0.0) && steps < 100) {
    const WheelSpeeds next = controlled_stop_step(w, 2.0, 0.05);
    EXPECT_LE(w.left_mps - next.left_mps, 0.1 + 1e-12);
    EXPECT_LE(w.right_mps - next.right_mps, 0.1 + 1e-12);
    if (next.left_mps != 0.0) EXPECT_NEAR(next.right_mps / next.left_mps, ratio, 1e-12);
    EXPECT_EQ(next.left_mps == 0.0, next.right_mps == 0.0);
    w = next;
    ++steps;
  }
  EXPECT_EQ(steps, 39);  // 3.87 m/s at 2 m/s^2 in 0.05 s steps
}

}  // namespace
}  // namespace ramp::app
