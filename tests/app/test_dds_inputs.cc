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

TEST(OdometryCheck, RejectsStaleSamplesOnlyWhenAnAgeLimitIsSet) {
  OdomRules rules;
  EXPECT_EQ(check_odometry(odom(10.0), rules, -INFINITY, 100.0), OdomVerdict::kAccepted);
  rules.max_age_s = 0.5;
  EXPECT_EQ(check_odometry(odom(10.0), rules, -INFINITY, 10.4), OdomVerdict::kAccepted);
  EXPECT_EQ(check_odometry(odom(10.0), rules, -INFINITY, 10.6), OdomVerdict::kStale);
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
