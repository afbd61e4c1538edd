// Two writers on the odometry topic, over DDS on loopback: the writer
// identity reaches the input gate from the sample info (its publication
// handle), the first writer taken is the source and the second is counted
// and refused. CYCLONEDDS_URI (set by ctest) keeps it on lo.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>

#include "app/dds/dds_inputs.hpp"
#include "app/dds/ros_convert.hpp"
#include "gate_rig.hpp"
#include "nav_msgs.h"
#include "ramp/rt/counter_schema.hpp"

namespace ramp::app::dds {
namespace {

nav_msgs_msg_dds__Odometry_ odometry(double stamp_s, double x_m) {
  static char frame[] = "odom", child[] = "base_link";
  nav_msgs_msg_dds__Odometry_ m{};
  m.header.frame_id = frame;
  m.child_frame_id = child;
  m.header.stamp = to_time(stamp_s);
  m.pose.pose.position.x = x_m;
  m.pose.pose.orientation.w = 1.0;
  return m;
}

// Waits (bounded) until the gate has judged `n` odometry samples.
std::uint64_t judged(const InputCounters& c) {
  std::uint64_t n = 0;
  for (const auto& v : c.odom) n += v.load();
  return n;
}
bool wait_judged(const InputCounters& c, std::uint64_t n) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (judged(c) < n) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

TEST(OdometryWriters, TheSecondWriterOnTheTopicIsRefusedAndCounted) {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  ASSERT_NE(uri, nullptr) << "run through ctest: DDS must stay on loopback";
  Settings s = default_settings();
  s.dds.domain_id = 130 + static_cast<int>(getpid() % 60);  // parallel tests never meet
  s.dds.goals_enabled = false;
  ASSERT_EQ(s.dds.odom_writer_policy, OdomWriterPolicy::kFirstWriter);
  GateRig rig(s);
  rt::Counter invalid;
  Participant p(s.dds.domain_id, uri, "");
  DdsInputs inputs(p, s, rig.gate, invalid);
  inputs.start();
  const QosSpec q{.reliable = true, .transient_local = false, .depth = 10};
  const Endpoint source = make_writer(p, &nav_msgs_msg_dds__Odometry__desc, "odom", q);
  const Endpoint other = make_writer(p, &nav_msgs_msg_dds__Odometry__desc, "odom", q);
  // Both writers matched before anything is written (best-effort reader).
  std::this_thread::sleep_for(std::chrono::milliseconds(300));

  const auto m1 = odometry(1.0, 0.5);
  ASSERT_GE(dds_write(source.entity, &m1), 0);
  ASSERT_TRUE(wait_judged(rig.gate.counters(), 1));
  const auto m2 = odometry(1.1, 7.0);
  ASSERT_GE(dds_write(other.entity, &m2), 0);
  ASSERT_TRUE(wait_judged(rig.gate.counters(), 2));
  const auto m3 = odometry(1.2, 0.6);
  ASSERT_GE(dds_write(source.entity, &m3), 0);
  ASSERT_TRUE(wait_judged(rig.gate.counters(), 3));
  inputs.stop();

  const auto& c = rig.gate.counters();
  EXPECT_EQ(c.odom[static_cast<int>(OdomVerdict::kAccepted)].load(), 2u);
  EXPECT_EQ(c.odom[static_cast<int>(OdomVerdict::kOtherWriter)].load(), 1u);
  OdomSample newest;
  ASSERT_EQ(rig.poses.latest(newest), ReadStatus::kOk);
  EXPECT_DOUBLE_EQ(newest.pose.translation_m.x(), 0.6) << "the second writer's pose never taken";
  // The refusal is in the counter description the status and `ramp top` walk.
  const std::string status = rt::counters_to_string(c);
  EXPECT_NE(status.find("odom.other_writer=1"), std::string::npos) << status;
  EXPECT_NE(status.find("odom.future_stamp=0"), std::string::npos) << status;
  EXPECT_NE(status.find("odom.source_changes=0"), std::string::npos) << status;
}

}  // namespace
}  // namespace ramp::app::dds
