// The whole stack on a real recording: every thread, every hand-off (run
// under TSan in the suite). The robot is parked; the replay ends, the LiDAR
// watchdog fires and the control cycle stops the robot.
#include <gtest/gtest.h>

#include <regex>
#include <thread>

#include "app/dds/telemetry_sources.hpp"
#include "app/runtime/stack.hpp"
#include "ramp/rt/counter_schema.hpp"
#include "ramp/rt/monotonic_clock.hpp"
#include "shared_data.hpp"

namespace ramp::app {
namespace {

TEST(StackReplay, Vlp16CaptureFlowsFromPacketsToWheelCommands) {
  RAMP_REQUIRE_SHARED("data/lidar/mrpt_sample_velodyne_vlp16_gps.pcap");
  Settings s = load_settings_file(std::string(RAMP_SOURCE_DIR) + "/config/sim.yaml");
  s.lidar.source = hal::LidarSourceKind::kPcap;
  s.lidar.pcap_file = test::shared_path("data/lidar/mrpt_sample_velodyne_vlp16_gps.pcap");
  s.lidar.model = hal::LidarModel::kVlp16;
  s.lidar.allowed_sources.clear();
  s.lidar.replay_rate = 1.0;
  s.runtime.rt_mode = RtMode::kOff;
  s.planner.samples = 256;  // small: this also runs under sanitizers
  s.planner.threads = 1;
  StackOptions o;
  o.use_can = false;
  o.static_pose = PlanarPose{};
  o.goal = Goal{15.0, 0.0};
  Stack stack(s, o);
  stack.start();
  ASSERT_EQ(stack.run_until_shutdown(/*duration_s=*/20.0, /*status_period_s=*/0.0), 0);
  // The lidar watchdog fires after the recording ends.
  const std::int64_t until =
      rt::monotonic_now_ns() + static_cast<std::int64_t>((s.watchdog.lidar_timeout_s + 0.3) * 1e9);
  while (rt::monotonic_now_ns() < until) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  stack.stop();

  EXPECT_TRUE(stack.lidar_counters().ended.load());
  EXPECT_GE(stack.lidar_counters().scans.load(), 4u) << "MRPT's capture holds 4 complete scans";
  EXPECT_EQ(stack.lidar_counters().slices_dropped.load(), 0u);
  EXPECT_GT(stack.mapper_counters().updates.load(), 0u);
  EXPECT_GT(stack.mapper_counters().free_cells.load(), 0u);
  EXPECT_GT(stack.control_status().plans.load(), 0u) << stack.final_report();
  EXPECT_EQ(stack.control_status().state.load(), DriveState::kNoLidar) << stack.final_report();

  // The final report and the status line come from walking Stack::visit:
  // every counter the stack describes is in the report with its value, and
  // every stage with samples is in the status line.
  const std::string report = stack.final_report();
  std::size_t counters = 0;
  rt::for_each_counter(stack, [&](const rt::CounterInfo& c) {
    ++counters;
    EXPECT_NE(report.find(std::string(c.name) + " "), std::string::npos) << c.name;
  });
  EXPECT_GE(counters, 80u);  // no CAN here
  const std::string line = stack.status_line();
  for (const char* stage : {"decode", "map", "plan", "wakeup", "loop"}) {
    EXPECT_NE(line.find(std::string(" ") + stage + " "), std::string::npos)
        << stage << ": " << line;
  }
  EXPECT_NE(line.find("lidar.slices+"), std::string::npos) << "first line: every counter moved";
  EXPECT_EQ(stack.status_line().find("lidar.slices+"), std::string::npos) << "nothing moved since";
}

// Counter names are dotted identifiers (status lines, the DDS status and
// tools key on them): every counter of the stack, of the CAN driver and of
// telemetry. The stack is built, not started (a UDP source on an ephemeral
// port: nothing is received).
TEST(CounterNames, EveryRegisteredCounterIsADottedIdentifier) {
  Settings s = load_settings_file(std::string(RAMP_SOURCE_DIR) + "/config/sim.yaml");
  s.lidar.source = hal::LidarSourceKind::kUdp;
  s.lidar.data_port = 0;
  s.runtime.rt_mode = RtMode::kOff;
  s.planner.samples = 64;
  s.planner.threads = 1;
  StackOptions o;
  o.use_can = false;
  const Stack stack(s, o);
  const std::regex dotted("[a-z0-9_.]+");
  std::size_t n = 0;
  const auto check = [&](const rt::CounterInfo& c) {
    ++n;
    EXPECT_TRUE(std::regex_match(c.name, dotted)) << '"' << c.name << '"';
  };
  rt::for_each_counter(stack, check);
  rt::for_each_counter(hal::WheelCounters{}, check, "can");
  rt::for_each_counter(hal::CanTransportCounters{}, check, "can.bus");
  rt::for_each_counter(dds::TelemetryCounters{}, check, "dds");
  EXPECT_GE(n, 100u);
}

}  // namespace
}  // namespace ramp::app
