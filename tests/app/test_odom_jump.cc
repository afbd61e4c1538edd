// The odometry jump check (app/runtime/odom_jump.hpp): what the speed allows
// between two samples, jumps held until the stream is consistent again, and
// bad samples (NaN, out of order) that must neither count nor move the
// reference.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "app/runtime/control_task.hpp"
#include "app/runtime/mapper_task.hpp"
#include "app/runtime/odom_jump.hpp"
#include "app/runtime/pose_provider.hpp"

namespace ramp::app {
namespace {

OdomJumpParams params() {
  return {.margin_m = 0.3, .resume_s = 0.5, .max_speed_mps = 5.0, .max_accel_mps2 = 3.0};
}

OdomSample sample(double t_s, double x_m, double y_m, double vx_mps = 0.0) {
  OdomSample s;
  s.stamp_s = t_s;
  s.pose = planar_pose(x_m, y_m, 0.0);
  s.vx_mps = vx_mps;
  return s;
}

TEST(OdomJump, AllowanceIsSpeedTimesIntervalWithTheGainInAGapPlusTheMargin) {
  const OdomJumpParams p = params();
  // 2.5 m/s over 20 ms: 0.05 m, + 0.5 * 3 * 0.02^2 = 0.0006 m, + 0.3 m.
  EXPECT_NEAR(odom_jump_allowance_m(0.02, 2.5, p), 0.05 + 0.0006 + 0.3, 1e-12);
  // A 2 s gap from standstill: accelerating at 3 m/s^2 covers 0.5 * 3 * 4 =
  // 6 m, under the top speed's 5 * 2 = 10 m.
  EXPECT_NEAR(odom_jump_allowance_m(2.0, 0.0, p), 6.0 + 0.3, 1e-12);
  // A longer gap is capped by the top speed.
  EXPECT_NEAR(odom_jump_allowance_m(10.0, 0.0, p), 50.0 + 0.3, 1e-12);
  // A faster claimed speed than the wheels can do counts as the top speed.
  EXPECT_NEAR(odom_jump_allowance_m(0.1, 40.0, p), 0.5 + 0.3, 1e-12);
}

TEST(OdomJump, SteadyDrivingAtSpeedIsConsistent) {
  OdomJumpMonitor m(params());
  EXPECT_EQ(m.offer(sample(0.0, 0.0, 0.0, 2.5), 2.5), PoseStep::kFirst);
  for (int i = 1; i <= 500; ++i) {
    const double t = 0.02 * i;
    ASSERT_EQ(m.offer(sample(t, 2.5 * t, 0.0, 2.5), 2.5), PoseStep::kConsistent) << t;
  }
  EXPECT_EQ(m.jumps(), 0u);
  EXPECT_FALSE(m.holding());
}

TEST(OdomJump, OneMetreSidewaysIsAJumpHeldUntilConsistentForResumeSeconds) {
  OdomJumpMonitor m(params());
  (void)m.offer(sample(0.0, 0.0, 0.0, 2.5), 2.5);
  ASSERT_EQ(m.offer(sample(0.02, 0.05, 0.0, 2.5), 2.5), PoseStep::kConsistent);
  EXPECT_EQ(m.offer(sample(0.04, 0.10, 1.0, 2.5), 2.5), PoseStep::kJump);
  EXPECT_EQ(m.jumps(), 1u);
  EXPECT_TRUE(m.holding());
  // 1.0012 m moved, 0.05 + 0.0006 + 0.3 allowed.
  EXPECT_NEAR(m.last_excess_m(), std::hypot(0.05, 1.0) - 0.3506, 1e-9);
  // The new frame is the reference: standing still in it is consistent, and
  // after resume_s of it the hold is released once.
  double t = 0.04;
  for (int i = 0; i < 24; ++i) {
    t += 0.02;
    ASSERT_EQ(m.offer(sample(t, 0.10, 1.0), 0.0), PoseStep::kConsistent);
    ASSERT_TRUE(m.holding()) << "released after " << t - 0.04 << " s";
  }
  t += 0.02;  // 0.5 s after the jump's sample
  EXPECT_EQ(m.offer(sample(t, 0.10, 1.0), 0.0), PoseStep::kConsistent);
  EXPECT_FALSE(m.holding());
  EXPECT_EQ(m.releases(), 1u);
}

TEST(OdomJump, AJumpDuringTheHoldRestartsIt) {
  OdomJumpMonitor m(params());
  (void)m.offer(sample(0.0, 0.0, 0.0), 0.0);
  ASSERT_EQ(m.offer(sample(0.1, 1.0, 0.0), 0.0), PoseStep::kJump);
  ASSERT_EQ(m.offer(sample(0.4, 1.0, 0.0), 0.0), PoseStep::kConsistent);
  ASSERT_EQ(m.offer(sample(0.5, 0.0, 0.0), 0.0), PoseStep::kJump);  // and back
  EXPECT_EQ(m.offer(sample(0.7, 0.0, 0.0), 0.0), PoseStep::kConsistent);
  EXPECT_TRUE(m.holding()) << "0.5 s after the first jump, 0.2 s after the second";
  EXPECT_EQ(m.offer(sample(1.0, 0.0, 0.0), 0.0), PoseStep::kConsistent);
  EXPECT_FALSE(m.holding());
  EXPECT_EQ(m.jumps(), 2u);
  EXPECT_EQ(m.releases(), 1u);
}

TEST(OdomJump, NonFinitePosesAreIgnoredAndKeepTheReference) {
  OdomJumpMonitor m(params());
  EXPECT_EQ(m.offer(sample(NAN, 0.0, 0.0), 0.0), PoseStep::kNonFinite) << "no NaN reference";
  EXPECT_EQ(m.offer(sample(0.0, 0.0, 0.0), 0.0), PoseStep::kFirst);
  EXPECT_EQ(m.offer(sample(0.02, NAN, 0.0), 0.0), PoseStep::kNonFinite);
  EXPECT_EQ(m.offer(sample(0.04, 0.0, INFINITY), 0.0), PoseStep::kNonFinite);
  EXPECT_EQ(m.offer(sample(0.06, 0.0, 0.0, NAN), 0.0), PoseStep::kNonFinite);
  EXPECT_EQ(m.offer(sample(0.08, 0.0, 0.0), NAN), PoseStep::kNonFinite);
  // Compared with the last good sample, not with a NaN one.
  EXPECT_EQ(m.offer(sample(0.10, 0.01, 0.0), 0.0), PoseStep::kConsistent);
  EXPECT_EQ(m.offer(sample(0.12, 1.5, 0.0), 0.0), PoseStep::kJump);
  EXPECT_EQ(m.jumps(), 1u);
}

TEST(OdomJump, OutOfOrderAndRepeatedStampsNeitherCountNorMoveTheReference) {
  OdomJumpMonitor m(params());
  (void)m.offer(sample(1.0, 0.0, 0.0), 0.0);
  // The control cycle reads the newest sample every cycle: odometry slower
  // than the cycle gives the same sample again.
  EXPECT_EQ(m.offer(sample(1.0, 0.0, 0.0), 0.0), PoseStep::kNotNewer);
  // Older, and 5 m away: not compared (its interval would be negative).
  EXPECT_EQ(m.offer(sample(0.9, 5.0, 0.0), 0.0), PoseStep::kNotNewer);
  EXPECT_EQ(m.jumps(), 0u);
  EXPECT_EQ(m.offer(sample(1.02, 0.01, 0.0), 0.0), PoseStep::kConsistent);
}

TEST(OdomJump, ZeroMarginTurnsTheCheckOffAndZeroResumeHoldsForEver) {
  OdomJumpParams off = params();
  off.margin_m = 0.0;
  OdomJumpMonitor none(off);
  (void)none.offer(sample(0.0, 0.0, 0.0), 0.0);
  EXPECT_EQ(none.offer(sample(0.02, 10.0, 0.0), 0.0), PoseStep::kConsistent);
  EXPECT_EQ(none.jumps(), 0u);

  OdomJumpParams latch = params();
  latch.resume_s = 0.0;
  OdomJumpMonitor m(latch);
  (void)m.offer(sample(0.0, 0.0, 0.0), 0.0);
  ASSERT_EQ(m.offer(sample(0.02, 1.0, 0.0), 0.0), PoseStep::kJump);
  for (int i = 2; i < 1000; ++i) (void)m.offer(sample(0.02 * i, 1.0, 0.0), 0.0);
  EXPECT_TRUE(m.holding());
  EXPECT_EQ(m.releases(), 0u);
}

TEST(OdomJump, TheFasterOfTheGivenSpeedAndTheTwistsCounts) {
  // A replay has no wheels: the estimator's own twist allows the motion.
  OdomJumpMonitor m(params());
  (void)m.offer(sample(0.0, 0.0, 0.0, 4.0), 0.0);
  EXPECT_EQ(m.offer(sample(0.1, 0.4, 0.0, 4.0), 0.0), PoseStep::kConsistent);
  // 0.4 m in 0.1 s from standstill with a standing twist: 0.015 + 0.3 allowed.
  OdomJumpMonitor still(params());
  (void)still.offer(sample(0.0, 0.0, 0.0), 0.0);
  EXPECT_EQ(still.offer(sample(0.1, 0.4, 0.0), 0.0), PoseStep::kJump);
  // On a slope the distance is 3D: 0.3 m up in 20 ms at 2 m/s is a jump.
  OdomJumpMonitor slope(params());
  OdomSample a = sample(0.0, 0.0, 0.0, 2.0), b = sample(0.02, 0.04, 0.0, 2.0);
  b.pose.translation_m.z() = 0.4;
  (void)slope.offer(a, 2.0);
  EXPECT_EQ(slope.offer(b, 2.0), PoseStep::kJump);
}

// The mapper's side: a clear asked for (ControlPorts::map_clears) empties
// the map before the next slice, and MapSnapshot::clears answers it only
// once a whole turn after the clear is in the map.
// The recovery around the monitor: one map clear asked for each release, and
// the robot standing until the map in use was built after the last one.
TEST(OdomJumpRecovery, AReleaseAsksOneClearAndStandsUntilAMapBuiltAfterIt) {
  OdomJumpRecovery r(params());
  EXPECT_FALSE(r.offer(sample(0.0, 0.0, 0.0), 0.0).jumped);
  EXPECT_FALSE(r.standing(true, 0));
  const OdomJumpRecovery::Step jump = r.offer(sample(0.05, 0.0, 1.0), 0.0);
  EXPECT_TRUE(jump.jumped);
  EXPECT_FALSE(jump.released);
  EXPECT_TRUE(r.standing(true, 0));
  int released_at = -1;
  for (int i = 1; i <= 12 && released_at < 0; ++i) {
    const OdomJumpRecovery::Step s = r.offer(sample(0.05 + 0.05 * i, 0.0, 1.0), 0.0);
    EXPECT_FALSE(s.jumped);
    if (s.released) released_at = i;
  }
  EXPECT_EQ(released_at, 10) << "0.5 s of consistent samples";
  EXPECT_EQ(r.clears_asked(), 1u);
  EXPECT_TRUE(r.standing(true, 0)) << "the map in use is from before the clear";
  EXPECT_TRUE(r.standing(false, 1)) << "no map yet";
  EXPECT_FALSE(r.standing(true, 1));
  // Asking does not repeat: the next consistent sample releases nothing.
  EXPECT_FALSE(r.offer(sample(0.65, 0.0, 1.0), 0.0).released);
  EXPECT_EQ(r.clears_asked(), 1u);
}

TEST(OdomJumpMapClear, TheMapIsClearedAndAnsweredAfterAWholeTurn) {
  Settings s = default_settings();
  s.map.size_m = 20.0;
  auto poses = make_pose_history(256);
  for (int i = 0; i <= 100; ++i) {
    OdomSample o;
    o.stamp_s = 0.01 * i;
    ASSERT_EQ(poses.writer.push(o), PushStatus::kOk);
  }
  auto pool = make_slice_pool(2, 64);
  auto static_pose = rt::make_value<bool>(false);
  auto map = rt::make_mailbox<MapSnapshot>();
  auto mismatch_ns = rt::make_value<std::int64_t>(0);
  auto scan_stamp = rt::make_value<double>(0.0);
  auto clears = rt::make_value<std::uint64_t>(0);
  MapperTask mapper(s, MapperPorts{.slices = std::move(pool.reader),
                                   .poses = std::move(poses.reader),
                                   .static_pose = std::move(static_pose.reader),
                                   .map = std::move(map.writer),
                                   .clock_mismatch_ns = std::move(mismatch_ns.writer),
                                   .last_scan_stamp_s = std::move(scan_stamp.writer),
                                   .map_clears = std::move(clears.reader)});
  SliceBuffer b;
  // A ring of ground points around the sensor, 3 m out.
  for (int k = 0; k < 64; ++k) {
    const double a = 2.0 * std::numbers::pi * k / 64.0;
    b.points.push_back({static_cast<float>(3.0 * std::cos(a)),
                        static_cast<float>(3.0 * std::sin(a)), -0.5f, 1.0f, 0.0f, 0, 0, 0});
  }
  b.count = b.points.size();
  const auto known_cells = [&] {
    EXPECT_TRUE(map.reader.try_take());
    const MapSnapshot& m = map.reader.front();
    return std::count_if(m.state.begin(), m.state.end(),
                         [](core::CellState c) { return c != core::CellState::kUnknown; });
  };
  b.scan_start_s = 0.1;
  mapper.process(b);
  const auto before = known_cells();
  ASSERT_GT(before, 0);
  EXPECT_EQ(map.reader.front().clears, 0u);

  clears.writer.store(1);
  b.count = 0;  // an empty slice of the same turn: the map is empty after it
  mapper.process(b);
  EXPECT_EQ(known_cells(), 0);
  EXPECT_EQ(mapper.counters().map_clears.load(), 1u);
  EXPECT_EQ(map.reader.front().clears, 0u) << "nothing of a whole turn in it yet";
  b.count = b.points.size();
  b.scan_start_s = 0.2;  // the next turn: the first one whole after the clear
  mapper.process(b);
  EXPECT_EQ(map.reader.front().clears, 0u);
  (void)map.reader.try_take();
  b.scan_start_s = 0.3;  // the turn from 0.2 s is complete
  mapper.process(b);
  EXPECT_GT(known_cells(), 0);
  EXPECT_EQ(map.reader.front().clears, 1u);
  EXPECT_EQ(mapper.counters().map_clears.load(), 1u);
}

}  // namespace
}  // namespace ramp::app
