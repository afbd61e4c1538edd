// Goals outside the odom frame: the input gate transforms them through the
// tree of /tf and /tf_static into odom, or refuses them with the reason; over
// DDS on loopback, a tf_static published before ramp's reader exists still
// arrives (transient local) and a goal in `map` is taken transformed.
// CYCLONEDDS_URI (set by ctest) keeps it on lo.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <string>
#include <thread>

#include "app/dds/dds_inputs.hpp"
#include "app/dds/ros_convert.hpp"
#include "app/dds/tf_mount.hpp"
#include "app/runtime/pose_provider.hpp"
#include "config_problems.hpp"
#include "gate_rig.hpp"
#include "geometry_msgs.h"
#include "ramp/rt/counter_schema.hpp"
#include "tf2_msgs.h"

namespace ramp::app {
namespace {

// map -> odom: odom's origin at (10, 5) in map, turned +90 deg.
core::Pose3 map_to_odom() {
  return {Eigen::Vector3d(10.0, 5.0, 0.0),
          Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()))};
}

// A point given in map, in odom: the inverse of map_to_odom applied.
Eigen::Vector3d in_odom(double x_m, double y_m) {
  const core::Pose3 t = map_to_odom();
  return t.rotation.conjugate() * (Eigen::Vector3d(x_m, y_m, 0.0) - t.translation_m);
}

std::uint64_t verdicts(const InputCounters& c, GoalVerdict v) {
  return c.goal[static_cast<std::size_t>(v)].load();
}

TEST(GoalFrames, AGoalInMapIsTakenInOdom) {
  GateRig rig(default_settings());
  ASSERT_EQ(rig.gate.on_transform({"map", "odom", 0.0, map_to_odom()}, true),
            TfInsertVerdict::kAccepted);
  EXPECT_EQ(rig.gate.on_goal({"map", 12.0, 9.0}), GoalVerdict::kAccepted);
  ASSERT_TRUE(rig.goal.try_take());
  const Eigen::Vector3d want = in_odom(12.0, 9.0);  // (4, -2)
  EXPECT_NEAR(rig.goal.front().x_m, want.x(), 1e-12);
  EXPECT_NEAR(rig.goal.front().y_m, want.y(), 1e-12);
  EXPECT_NEAR(want.x(), 4.0, 1e-12);
  EXPECT_NEAR(want.y(), -2.0, 1e-12);
  // A goal in odom needs no transform and is taken as given.
  EXPECT_EQ(rig.gate.on_goal({"odom", 1.0, 2.0}), GoalVerdict::kAccepted);
  ASSERT_TRUE(rig.goal.try_take());
  EXPECT_DOUBLE_EQ(rig.goal.front().x_m, 1.0);
}

TEST(GoalFrames, AGoalAtItsStampUsesTheTransformOfThatTime) {
  GateRig rig(default_settings());
  // A localiser correcting odom's drift: map -> odom moves 1 m along x in 1 s.
  ASSERT_EQ(rig.gate.on_transform({"map", "odom", 100.0, core::Pose3{}}, false),
            TfInsertVerdict::kAccepted);
  core::Pose3 later;
  later.translation_m.x() = 1.0;
  ASSERT_EQ(rig.gate.on_transform({"map", "odom", 101.0, later}, false),
            TfInsertVerdict::kAccepted);
  EXPECT_EQ(rig.gate.on_goal({"map", 5.0, 0.0, 0.0, 100.5}), GoalVerdict::kAccepted);
  ASSERT_TRUE(rig.goal.try_take());
  EXPECT_NEAR(rig.goal.front().x_m, 4.5, 1e-12);
  // Stamp 0: the latest transform.
  EXPECT_EQ(rig.gate.on_goal({"map", 5.0, 0.0, 0.0, 0.0}), GoalVerdict::kAccepted);
  ASSERT_TRUE(rig.goal.try_take());
  EXPECT_NEAR(rig.goal.front().x_m, 4.0, 1e-12);
}

TEST(GoalFrames, GoalsThatCannotBeTransformedAreRefusedWithTheReason) {
  GateRig rig(default_settings());
  ASSERT_EQ(rig.gate.on_transform({"map", "odom", 50.0, map_to_odom()}, false),
            TfInsertVerdict::kAccepted);
  ASSERT_EQ(rig.gate.on_transform({"earth", "utm", 0.0, core::Pose3{}}, true),
            TfInsertVerdict::kAccepted);
  EXPECT_EQ(rig.gate.on_goal({"utm", 1.0, 0.0}), GoalVerdict::kFrameNotConnected);
  EXPECT_EQ(rig.gate.on_goal({"gps", 1.0, 0.0}), GoalVerdict::kFrameUnknown);
  EXPECT_EQ(rig.gate.on_goal({"map", 1.0, 0.0, 0.0, 40.0}), GoalVerdict::kStampTooOld);
  EXPECT_EQ(rig.gate.on_goal({"map", 1.0, 0.0, 0.0, 51.0}), GoalVerdict::kStampTooNew);
  EXPECT_EQ(rig.gate.on_goal({"map", 1.0, 0.0, 0.0, NAN}), GoalVerdict::kNonFinite);
  EXPECT_FALSE(rig.goal.try_take());
  const InputCounters& c = rig.gate.counters();
  EXPECT_EQ(c.last_goal_verdict.load(), GoalVerdict::kNonFinite);
  for (auto v : {GoalVerdict::kFrameNotConnected, GoalVerdict::kFrameUnknown,
                 GoalVerdict::kStampTooOld, GoalVerdict::kStampTooNew}) {
    EXPECT_EQ(verdicts(c, v), 1u) << goal_verdict_name(v);
  }
  // In the counter description the status and `ramp top` walk.
  const std::string status = rt::counters_to_string(c);
  EXPECT_NE(status.find("goal.frame_not_connected=1"), std::string::npos) << status;
  EXPECT_NE(status.find("tf.accepted=2"), std::string::npos) << status;
  EXPECT_NE(status.find("tf.lookup_unknown_frame=1"), std::string::npos) << status;
}

TEST(GoalFrames, WithTfOffAGoalOutsideOdomIsTheWrongFrame) {
  Settings s = default_settings();
  s.tf.enabled = false;
  GateRig rig(s);
  EXPECT_EQ(rig.gate.on_transform({"map", "odom", 0.0, map_to_odom()}, true),
            TfInsertVerdict::kAccepted);
  EXPECT_EQ(rig.gate.on_goal({"map", 12.0, 9.0}), GoalVerdict::kWrongFrame);
  EXPECT_FALSE(rig.goal.try_take());
}

TEST(TfSettings, ProblemsNameTheKeyAndWhatIsAllowed) {
  EXPECT_TRUE(test::config_problems("tf:\n  history_s: 10.0\n").empty());
  EXPECT_TRUE(test::any_contains(
      test::config_problems("dds:\n  enabled: false\ntf:\n  lidar_mount_from_tf: true\n"),
      "tf.lidar_mount_from_tf: found 'true', allowed: false while tf.enabled or dds.enabled"));
  EXPECT_TRUE(test::any_contains(
      test::config_problems("tf:\n  max_frames: 4096\n  edge_samples: 100000\n"),
      "tf.edge_samples: found '100000', allowed: tf.max_frames x tf.edge_samples at most"));
  EXPECT_TRUE(test::any_contains(test::config_problems("tf:\n  lidar_frame_id: base_link\n"),
                                 "tf.lidar_frame_id: found 'base_link', allowed: a frame name"));
  EXPECT_TRUE(test::any_contains(test::config_problems("tf:\n  history_s: 0\n"),
                                 "tf.history_s: found '0'"));
}

TEST(GoalFrames, DecodesATransformStamped) {
  geometry_msgs_msg_dds__TransformStamped_ m{};
  char parent[] = "map";
  m.header.frame_id = parent;
  m.child_frame_id = nullptr;
  m.header.stamp = {7, 250'000'000};
  m.transform.translation = {1.0, 2.0, 3.0};
  m.transform.rotation = {0.0, 0.0, 1.0, 0.0};
  const TfInput in = dds::decode_transform(m);
  EXPECT_EQ(in.parent, "map");
  EXPECT_EQ(in.child, "");
  EXPECT_DOUBLE_EQ(in.stamp_s, 7.25);
  EXPECT_DOUBLE_EQ(in.transform.translation_m.y(), 2.0);
  EXPECT_DOUBLE_EQ(in.transform.rotation.z(), 1.0);
  EXPECT_DOUBLE_EQ(in.transform.rotation.w(), 0.0);
}

// Over DDS on loopback.
bool wait_for(const std::function<bool()>& done) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!done()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

geometry_msgs_msg_dds__PoseStamped_ goal_in(char* frame, double x_m, double y_m) {
  geometry_msgs_msg_dds__PoseStamped_ m{};
  m.header.frame_id = frame;
  m.pose.position.x = x_m;
  m.pose.position.y = y_m;
  m.pose.orientation.w = 1.0;
  return m;
}

TEST(GoalFramesOverDds, StaticTransformsPublishedBeforeRampStartedTransformAGoal) {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  ASSERT_NE(uri, nullptr) << "run through ctest: DDS must stay on loopback";
  Settings s = default_settings();
  s.dds.domain_id = 130 + static_cast<int>(getpid() % 60);  // parallel tests never meet
  dds::Participant p(s.dds.domain_id, uri, "");
  // A static broadcaster as tf2_ros makes it: reliable, transient local, depth 1.
  const dds::Endpoint tf_static =
      dds::make_writer(p, &tf2_msgs_msg_dds__TFMessage__desc, s.tf.static_topic,
                       {.reliable = true, .transient_local = true, .depth = 1});
  char map[] = "map", odom[] = "odom", utm[] = "utm", earth[] = "earth";
  geometry_msgs_msg_dds__TransformStamped_ edges[2]{};
  edges[0].header.frame_id = map;
  edges[0].child_frame_id = odom;
  const core::Pose3 t = map_to_odom();
  edges[0].transform.translation = {t.translation_m.x(), t.translation_m.y(), 0.0};
  edges[0].transform.rotation = {t.rotation.x(), t.rotation.y(), t.rotation.z(), t.rotation.w()};
  edges[1].header.frame_id = earth;
  edges[1].child_frame_id = utm;
  edges[1].transform.rotation.w = 1.0;
  tf2_msgs_msg_dds__TFMessage_ msg{};
  msg.transforms._buffer = edges;
  msg.transforms._length = msg.transforms._maximum = 2;
  ASSERT_GE(dds_write(tf_static.entity, &msg), 0);

  GateRig rig(s);
  rt::Counter invalid;
  dds::DdsInputs inputs(p, s, rig.gate, invalid);
  inputs.start();
  const InputCounters& c = rig.gate.counters();
  ASSERT_TRUE(wait_for([&] { return c.tf.insert[0].load() == 2; }))
      << "the transient-local tf_static never arrived";
  const dds::Endpoint goal = dds::make_writer(p, &geometry_msgs_msg_dds__PoseStamped__desc,
                                              s.dds.goal_topic, {.reliable = true, .depth = 10});
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // matched before writing
  const auto in_map = goal_in(map, 12.0, 9.0);
  ASSERT_GE(dds_write(goal.entity, &in_map), 0);
  ASSERT_TRUE(wait_for([&] { return verdicts(c, GoalVerdict::kAccepted) == 1; }));
  const auto in_utm = goal_in(utm, 1.0, 1.0);
  ASSERT_GE(dds_write(goal.entity, &in_utm), 0);
  ASSERT_TRUE(wait_for([&] { return verdicts(c, GoalVerdict::kFrameNotConnected) == 1; }));
  inputs.stop();

  ASSERT_TRUE(rig.goal.try_take());
  const Eigen::Vector3d want = in_odom(12.0, 9.0);
  EXPECT_NEAR(rig.goal.front().x_m, want.x(), 1e-9);
  EXPECT_NEAR(rig.goal.front().y_m, want.y(), 1e-9);
  EXPECT_EQ(c.last_goal_verdict.load(), GoalVerdict::kFrameNotConnected);
  EXPECT_EQ(invalid.load(), 0u);
}

}  // namespace
}  // namespace ramp::app

namespace ramp::app::dds {
namespace {

TEST(LidarMount, ATransformGivesTheConfigsAngles) {
  const hal::Extrinsics e{0.4, -0.1, 1.2, 3.0, -15.0, 90.0};
  const hal::Extrinsics back = extrinsics_of(extrinsics_pose(e));
  EXPECT_NEAR(back.x_m, 0.4, 1e-12);
  EXPECT_NEAR(back.z_m, 1.2, 1e-12);
  EXPECT_NEAR(back.roll_deg, 3.0, 1e-9);
  EXPECT_NEAR(back.pitch_deg, -15.0, 1e-9);
  EXPECT_NEAR(back.yaw_deg, 90.0, 1e-9);
}

TEST(LidarMount, FromTfStaticWhenPublishedElseTheConfigSayingWhy) {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  ASSERT_NE(uri, nullptr) << "run through ctest: DDS must stay on loopback";
  Settings s = default_settings();
  s.dds.domain_id = 130 + static_cast<int>((getpid() + 7) % 60);
  s.tf.mount_wait_s = 0.3;
  s.lidar.extrinsics = {0.0, 0.0, 0.85, 0.0, 0.0, 0.0};
  // Off: the config, without DDS.
  EXPECT_FALSE(lidar_mount(s).from_tf);
  s.tf.lidar_mount_from_tf = true;
  // Nothing on /tf_static: the config, and the message says why.
  const LidarMount none = lidar_mount(s);
  EXPECT_FALSE(none.from_tf);
  EXPECT_DOUBLE_EQ(none.extrinsics.z_m, 0.85);
  EXPECT_NE(none.source.find("no base_link -> velodyne on /tf_static within 0.3 s"),
            std::string::npos)
      << none.source;
  // robot_state_publisher's fixed joint, published before ramp starts.
  Participant p(s.dds.domain_id, uri, "");
  const Endpoint w = make_writer(p, &tf2_msgs_msg_dds__TFMessage__desc, s.tf.static_topic,
                                 {.reliable = true, .transient_local = true, .depth = 1});
  char base[] = "base_link", lidar[] = "velodyne";
  geometry_msgs_msg_dds__TransformStamped_ edge{};
  edge.header.frame_id = base;
  edge.child_frame_id = lidar;
  const core::Pose3 mount = extrinsics_pose({0.3, 0.0, 1.1, 0.0, -10.0, 0.0});
  edge.transform.translation = {0.3, 0.0, 1.1};
  edge.transform.rotation = {mount.rotation.x(), mount.rotation.y(), mount.rotation.z(),
                             mount.rotation.w()};
  tf2_msgs_msg_dds__TFMessage_ msg{};
  msg.transforms._buffer = &edge;
  msg.transforms._length = msg.transforms._maximum = 1;
  ASSERT_GE(dds_write(w.entity, &msg), 0);
  s.tf.mount_wait_s = 5.0;  // discovery on a loaded machine
  const LidarMount got = lidar_mount(s);
  EXPECT_TRUE(got.from_tf);
  EXPECT_EQ(got.source, "/tf_static base_link -> velodyne");
  EXPECT_NEAR(got.extrinsics.x_m, 0.3, 1e-12);
  EXPECT_NEAR(got.extrinsics.z_m, 1.1, 1e-12);
  EXPECT_NEAR(got.extrinsics.pitch_deg, -10.0, 1e-9);
}

}  // namespace
}  // namespace ramp::app::dds
