// The checks every odometry sample and goal passes before the stack uses it
// (stale, backwards time, NaN, wrong frame, goal too far), the ROS message
// decoders, and the input gate that counts each verdict.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "app/dds/ros_convert.hpp"
#include "app/runtime/input_gate.hpp"
#include "app/runtime/mapper_task.hpp"
#include "app/runtime/pose_provider.hpp"
#include "gate_rig.hpp"

namespace ramp::app {
namespace {

OdomInput odom(double stamp_s, double x_m = 0.0) {
  OdomInput in;
  in.frame_id = "odom";
  in.child_frame_id = "base_link";
  in.sample.stamp_s = stamp_s;
  in.sample.pose = planar_pose(x_m, 0.0, 0.0);
  return in;
}

TEST(OdometryCheck, AcceptsAWellFormedSample) {
  EXPECT_EQ(check_odometry(odom(10.0), OdomRules{}, 9.9, 10.05), OdomVerdict::kAccepted);
}

TEST(OdometryCheck, RejectsWrongFrames) {
  OdomInput in = odom(10.0);
  in.frame_id = "map";
  EXPECT_EQ(check_odometry(in, OdomRules{}, -INFINITY, 10.0), OdomVerdict::kWrongFrame);
  in = odom(10.0);
  in.child_frame_id = "";
  EXPECT_EQ(check_odometry(in, OdomRules{}, -INFINITY, 10.0), OdomVerdict::kWrongFrame);
}

TEST(OdometryCheck, RejectsNonFiniteValues) {
  OdomInput in = odom(10.0);
  in.sample.pose.translation_m.y() = NAN;
  EXPECT_EQ(check_odometry(in, OdomRules{}, -INFINITY, 10.0), OdomVerdict::kNonFinite);
  in = odom(NAN);
  EXPECT_EQ(check_odometry(in, OdomRules{}, -INFINITY, 10.0), OdomVerdict::kNonFinite);
  in = odom(10.0);
  in.sample.vx_mps = INFINITY;
  EXPECT_EQ(check_odometry(in, OdomRules{}, -INFINITY, 10.0), OdomVerdict::kNonFinite);
  in = odom(10.0);
  in.sample.pose.rotation = Eigen::Quaterniond(0.0, 0.0, 0.0, 0.0);
  EXPECT_EQ(check_odometry(in, OdomRules{}, -INFINITY, 10.0), OdomVerdict::kBadRotation);
}

TEST(OdometryCheck, RejectsTimeGoingBackwardsOrRepeating) {
  EXPECT_EQ(check_odometry(odom(10.0), OdomRules{}, 10.5, 11.0), OdomVerdict::kBackwards);
  EXPECT_EQ(check_odometry(odom(10.0), OdomRules{}, 10.0, 11.0), OdomVerdict::kBackwards);
}

// Too old (dds.odom_max_age_s) or ahead of the clock (dds.odom_max_future_skew_s),
// each only when its limit is set.
TEST(OdometryCheck, RejectsStampsOutsideTheClockWindowOnlyWhenALimitIsSet) {
  OdomRules rules;
  EXPECT_EQ(check_odometry(odom(10.0), rules, -INFINITY, 100.0), OdomVerdict::kAccepted);
  EXPECT_EQ(check_odometry(odom(1000.0), rules, -INFINITY, 10.0), OdomVerdict::kAccepted);
  rules.max_age_s = 0.5;
  rules.max_future_s = 0.25;
  EXPECT_EQ(check_odometry(odom(10.0), rules, -INFINITY, 10.4), OdomVerdict::kAccepted);
  EXPECT_EQ(check_odometry(odom(10.0), rules, -INFINITY, 10.6), OdomVerdict::kStale);
  EXPECT_EQ(check_odometry(odom(10.2), rules, -INFINITY, 10.0), OdomVerdict::kAccepted);
  EXPECT_EQ(check_odometry(odom(10.3), rules, -INFINITY, 10.0), OdomVerdict::kFuture);
  EXPECT_STREQ(odom_verdict_name(OdomVerdict::kFuture), "future_stamp");
}

TEST(GoalCheck, VerdictsForEachReason) {
  GoalRules rules;
  rules.max_distance_m = 25.0;
  EXPECT_EQ(check_goal({"odom", 10.0, 0.0}, rules, 0.0, 0.0), GoalVerdict::kAccepted);
  EXPECT_EQ(check_goal({"map", 10.0, 0.0}, rules, 0.0, 0.0), GoalVerdict::kWrongFrame);
  EXPECT_EQ(check_goal({"odom", NAN, 0.0}, rules, 0.0, 0.0), GoalVerdict::kNonFinite);
  EXPECT_EQ(check_goal({"odom", 30.0, 0.0}, rules, 0.0, 0.0), GoalVerdict::kTooFar);
  EXPECT_EQ(check_goal({"odom", 30.0, 0.0}, rules, 10.0, 0.0), GoalVerdict::kAccepted);
  rules.enabled = false;
  EXPECT_EQ(check_goal({"odom", 10.0, 0.0}, rules, 0.0, 0.0), GoalVerdict::kDisabled);
  EXPECT_STREQ(goal_verdict_name(GoalVerdict::kTooFar), "too far (dds.goal_max_distance_m)");
}

class InputGateTest : public ::testing::Test {
 protected:
  InputGateTest() : settings_(default_settings()), rig_(settings_), gate_(rig_.gate) {}
  Settings settings_;
  GateRig rig_;
  InputGate& gate_;
};

TEST_F(InputGateTest, CountsEveryVerdictAndStoresOnlyAcceptedSamples) {
  EXPECT_EQ(gate_.on_odometry(odom(1.0, 1.0), 0.0), OdomVerdict::kAccepted);
  EXPECT_EQ(gate_.on_odometry(odom(0.5, 2.0), 0.0), OdomVerdict::kBackwards);
  OdomInput bad = odom(2.0);
  bad.frame_id = "world";
  EXPECT_EQ(gate_.on_odometry(bad, 0.0), OdomVerdict::kWrongFrame);
  EXPECT_EQ(gate_.on_odometry(odom(2.0, 3.0), 0.0), OdomVerdict::kAccepted);
  const auto& c = gate_.counters();
  EXPECT_EQ(c.odom[static_cast<int>(OdomVerdict::kAccepted)].load(), 2u);
  EXPECT_EQ(c.odom[static_cast<int>(OdomVerdict::kBackwards)].load(), 1u);
  EXPECT_EQ(c.odom[static_cast<int>(OdomVerdict::kWrongFrame)].load(), 1u);
  EXPECT_EQ(rig_.poses.pushed(), 2u);
  OdomSample s;
  ASSERT_EQ(rig_.poses.latest(s), ReadStatus::kOk);
  EXPECT_DOUBLE_EQ(s.pose.translation_m.x(), 3.0);
}

TEST_F(InputGateTest, RealOdometryReplacesAStaticPose) {
  gate_.preset_static_pose(OdomSample{});  // stamp 0, as Stack does
  EXPECT_TRUE(rig_.static_pose.load());
  EXPECT_EQ(gate_.on_odometry(odom(1234.5), 0.0), OdomVerdict::kAccepted);
  EXPECT_FALSE(rig_.static_pose.load());
}

// One sample stamped an hour ahead must not hold back every real sample
// after it (the robot locked out until restart): it is refused and counted,
// and the real samples after it are taken.
TEST(InputGateConfig, AFutureStampIsRefusedAndRealSamplesAfterItAreTaken) {
  Settings s = default_settings();
  s.dds.odom_max_future_skew_s = 0.25;
  GateRig rig(s);
  const double now_s = 1000.0;
  EXPECT_EQ(rig.gate.on_odometry(odom(now_s - 0.02, 1.0), now_s), OdomVerdict::kAccepted);
  EXPECT_EQ(rig.gate.on_odometry(odom(now_s + 3600.0, 9.0), now_s), OdomVerdict::kFuture);
  for (int i = 1; i <= 5; ++i) {
    const double t = now_s + 0.02 * i;
    EXPECT_EQ(rig.gate.on_odometry(odom(t - 0.01, 1.0 + 0.01 * i), t), OdomVerdict::kAccepted) << i;
  }
  const auto& c = rig.gate.counters();
  EXPECT_EQ(c.odom[static_cast<int>(OdomVerdict::kFuture)].load(), 1u);
  EXPECT_EQ(c.odom[static_cast<int>(OdomVerdict::kAccepted)].load(), 6u);
  OdomSample newest;
  ASSERT_EQ(rig.poses.latest(newest), ReadStatus::kOk);
  EXPECT_DOUBLE_EQ(newest.pose.translation_m.x(), 1.05);
}

OdomInput odom_from(std::uint64_t writer, double stamp_s, double x_m, std::int64_t received_ns) {
  OdomInput in = odom(stamp_s, x_m);
  in.writer = writer;
  in.sample.received_ns = received_ns;
  return in;
}

// dds.odom_writer_policy first_writer: the first writer taken is the source; a
// second one on the topic is counted and refused while the source speaks,
// and takes over only once the source has been silent beyond the pose timeout.
TEST(InputGateConfig, ASecondOdometryWriterIsRefusedWhileTheSourceSpeaks) {
  Settings s = default_settings();
  ASSERT_EQ(s.dds.odom_writer_policy, OdomWriterPolicy::kFirstWriter);
  GateRig rig(s);
  constexpr std::uint64_t kSource = 0x1001, kOther = 0x2002;
  constexpr std::int64_t kMs = 1'000'000;
  EXPECT_EQ(rig.gate.on_odometry(odom_from(kSource, 1.00, 0.0, 100 * kMs), 0.0),
            OdomVerdict::kAccepted);
  EXPECT_EQ(rig.gate.on_odometry(odom_from(kOther, 1.01, 5.0, 110 * kMs), 0.0),
            OdomVerdict::kOtherWriter);
  EXPECT_EQ(rig.gate.on_odometry(odom_from(kSource, 1.02, 0.1, 120 * kMs), 0.0),
            OdomVerdict::kAccepted);
  const auto& c = rig.gate.counters();
  EXPECT_EQ(c.odom[static_cast<int>(OdomVerdict::kOtherWriter)].load(), 1u);
  OdomSample newest;
  ASSERT_EQ(rig.poses.latest(newest), ReadStatus::kOk);
  EXPECT_DOUBLE_EQ(newest.pose.translation_m.x(), 0.1) << "the other writer's pose never taken";
  // The source silent beyond watchdog.pose_timeout_s (a restarted estimator):
  // the other writer takes over, counted.
  const auto silent_ns = static_cast<std::int64_t>(s.watchdog.pose_timeout_s * 1e9) + 10 * kMs;
  EXPECT_EQ(rig.gate.on_odometry(odom_from(kOther, 1.50, 0.2, 120 * kMs + silent_ns), 0.0),
            OdomVerdict::kAccepted);
  EXPECT_EQ(c.source_changes.load(), 1u);
  EXPECT_EQ(rig.gate.on_odometry(odom_from(kSource, 1.60, 0.3, 130 * kMs + silent_ns), 0.0),
            OdomVerdict::kOtherWriter)
      << "the old source is now the second writer";
}

TEST(InputGateConfig, AnyWriterPolicyTakesEveryWriter) {
  Settings s = default_settings();
  s.dds.odom_writer_policy = OdomWriterPolicy::kAny;
  GateRig rig(s);
  EXPECT_EQ(rig.gate.on_odometry(odom_from(1, 1.0, 0.0, 1), 0.0), OdomVerdict::kAccepted);
  EXPECT_EQ(rig.gate.on_odometry(odom_from(2, 1.1, 0.0, 2), 0.0), OdomVerdict::kAccepted);
  EXPECT_EQ(rig.gate.counters().odom[static_cast<int>(OdomVerdict::kOtherWriter)].load(), 0u);
}

TEST(GoalRulesOfAConfig, GoalsBeyondTheMapUpToTheConfiguredDistance) {
  Settings s = default_settings();
  const GoalRules beyond = goal_rules(s.dds, s.map.size_m);
  EXPECT_GT(beyond.max_distance_m, 5.0 * s.map.size_m);  // the default: well beyond the map
  EXPECT_EQ(check_goal({"odom", 2.0 * s.map.size_m, 0.0}, beyond, 0.0, 0.0),
            GoalVerdict::kAccepted);
  s.dds.goal_max_distance_m = 0.0;  // 0: half the map, as before far goals were taken
  const GoalRules half = goal_rules(s.dds, s.map.size_m);
  EXPECT_DOUBLE_EQ(half.max_distance_m, 0.5 * s.map.size_m);
  EXPECT_EQ(check_goal({"odom", 0.6 * s.map.size_m, 0.0}, half, 0.0, 0.0), GoalVerdict::kTooFar);
}

TEST_F(InputGateTest, GoalsTooFarAreRefusedWithAReasonAndCancelClearsTheGoal) {
  ASSERT_EQ(gate_.on_odometry(odom(1.0, 0.0), 0.0), OdomVerdict::kAccepted);
  const double far = settings_.dds.goal_max_distance_m + 2.0;  // the configured limit
  EXPECT_EQ(gate_.on_goal({"odom", far, 0.0}), GoalVerdict::kTooFar);
  EXPECT_EQ(gate_.counters().last_goal_verdict.load(), GoalVerdict::kTooFar);
  EXPECT_FALSE(rig_.goal.try_take());
  EXPECT_EQ(gate_.on_goal({"odom", 5.0, 1.0}), GoalVerdict::kAccepted);
  ASSERT_TRUE(rig_.goal.try_take());
  EXPECT_TRUE(rig_.goal.front().active);
  EXPECT_DOUBLE_EQ(rig_.goal.front().x_m, 5.0);
  gate_.on_cancel();
  ASSERT_TRUE(rig_.goal.try_take());
  EXPECT_FALSE(rig_.goal.front().active);
}

TEST(InputGateConfig, GoalsSwitchedOffInConfigAreRefused) {
  Settings s = default_settings();
  s.dds.goals_enabled = false;
  GateRig rig(s);
  EXPECT_EQ(rig.gate.on_goal({"odom", 1.0, 0.0}), GoalVerdict::kDisabled);
  EXPECT_FALSE(rig.goal.try_take());
}

TEST(DdsConfig, OdometryFrameMustDifferFromTheBaseFrame) {
  EXPECT_THROW((void)load_settings_text("dds:\n  odom_frame_id: base_link\n"), ConfigError);
  EXPECT_NO_THROW((void)load_settings_text("dds:\n  odom_frame_id: odom\n"));
}

TEST(RosDecode, OdometryFieldsAndNullStrings) {
  nav_msgs_msg_dds__Odometry_ m;
  std::memset(&m, 0, sizeof(m));
  char frame[] = "odom";
  m.header.frame_id = frame;
  m.child_frame_id = nullptr;  // a decoder must not trust the pointers either
  m.header.stamp = {12, 500'000'000};
  m.pose.pose.position = {1.0, 2.0, 3.0};
  m.pose.pose.orientation = {0.0, 0.0, 0.0, 1.0};
  m.twist.twist.linear.x = 0.7;
  m.twist.twist.angular.z = -0.2;
  const OdomInput in = dds::decode_odometry(m, 42);
  EXPECT_EQ(in.frame_id, "odom");
  EXPECT_EQ(in.child_frame_id, "");
  EXPECT_DOUBLE_EQ(in.sample.stamp_s, 12.5);
  EXPECT_EQ(in.sample.received_ns, 42);
  EXPECT_DOUBLE_EQ(in.sample.pose.translation_m.z(), 3.0);
  EXPECT_DOUBLE_EQ(in.sample.vx_mps, 0.7);
  EXPECT_DOUBLE_EQ(in.sample.wz_radps, -0.2);
  m.header.stamp.nanosec = 2'000'000'000u;  // not a ROS time
  EXPECT_TRUE(std::isnan(dds::decode_odometry(m, 0).sample.stamp_s));
}

TEST(RosEncode, OccupancyValuesAndTimeRoundTrip) {
  EXPECT_EQ(dds::occupancy_of(core::CellState::kUnknown), -1);
  EXPECT_EQ(dds::occupancy_of(core::CellState::kFree), 0);
  EXPECT_EQ(dds::occupancy_of(core::CellState::kOccupied), 100);
  const auto t = dds::to_time(1.999999999);
  EXPECT_EQ(t.sec, 1);
  EXPECT_EQ(t.nanosec, 999'999'999u);
  EXPECT_NEAR(dds::to_seconds(dds::to_time(123.25)), 123.25, 1e-9);
}

// A LiDAR clock far from the odometry clock: the slice is not mapped, it is
// counted, and the control cycle is told (not a silent smear).
TEST(MapperClock, SlicesOutsideThePoseHistoryAreCountedNotMapped) {
  Settings s = default_settings();
  s.map.size_m = 20.0;
  auto poses = make_pose_history(256);
  for (int i = 1; i <= 20; ++i) {
    OdomSample o;
    o.stamp_s = 100.0 + 0.01 * i;  // the estimator's clock: t = 100 s
    ASSERT_EQ(poses.writer.push(o), PushStatus::kOk);
  }
  auto pool = make_slice_pool(2, 16);
  auto static_pose = rt::make_value<bool>(false);
  auto map = rt::make_mailbox<MapSnapshot>();
  auto mismatch_ns = rt::make_value<std::int64_t>(0);
  auto scan_stamp = rt::make_value<double>(0.0);
  MapperTask mapper(s, MapperPorts{.slices = std::move(pool.reader),
                                   .poses = std::move(poses.reader),
                                   .static_pose = std::move(static_pose.reader),
                                   .map = std::move(map.writer),
                                   .clock_mismatch_ns = std::move(mismatch_ns.writer),
                                   .last_scan_stamp_s = std::move(scan_stamp.writer)});
  SliceBuffer b;
  b.points.assign(16, core::LidarPoint{5.0f, 0.0f, -0.5f, 1.0f, 0.0f, 0, 0, 0});
  b.count = 16;
  b.scan_start_s = 1.7e9;  // the LiDAR's wall clock
  mapper.process(b);
  EXPECT_EQ(mapper.counters().slices_clock_mismatch.load(), 1u);
  EXPECT_EQ(mapper.counters().updates.load(), 0u);
  EXPECT_NE(mismatch_ns.reader.load(), 0);
  b.scan_start_s = 100.1;  // within the history: mapped
  mapper.process(b);
  EXPECT_EQ(mapper.counters().updates.load(), 1u);
  EXPECT_EQ(mapper.counters().slices_clock_mismatch.load(), 1u);
}

}  // namespace
}  // namespace ramp::app
