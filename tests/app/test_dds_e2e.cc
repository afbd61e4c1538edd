// The running binary as a DDS node, on loopback: `ramp replay` of a real
// capture in a child process; this test is an independent participant that
// publishes odometry (stamped in the LiDAR's clock, as a simulator would) and
// a goal, and must receive the map, the plan, the wheel commands, the status
// and the diagnostics, and see its inputs acted on (the status shows the goal
// and the published pose). The optional scan and rollout clouds are switched
// on and checked too. CYCLONEDDS_URI (set by ctest) keeps it on lo.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

#include "app/dds/dds_entities.hpp"
#include "app/dds/ros_convert.hpp"
#include "dds_test_support.hpp"
#include "diagnostic_msgs.h"
#include "geometry_msgs.h"
#include "nav_msgs.h"
#include "ramp/hal/net/pcap_source.hpp"
#include "ramp_msgs.h"
#include "sensor_msgs.h"
#include "shared_data.hpp"

namespace ramp::app::dds {
namespace {

using namespace support;  // NOLINT(google-build-using-namespace): the tests' own helpers

// Header stamps are the data's clock (here the capture's); publish-to-take
// latency comes from the writer's source timestamp (the system clock).
// Printed, never asserted.
double stamp_s(const builtin_interfaces_msg_dds__Time_& t) { return t.sec + 1e-9 * t.nanosec; }

// The capture's time span: its first and last packet's capture time.
struct Span {
  double first_s = INFINITY, last_s = -INFINITY;
  bool holds(double t_s) const { return t_s >= first_s && t_s <= last_s + 1e-3; }
};
Span capture_span(const std::string& pcap) {
  hal::PcapSource src(pcap, 0.0);
  Span s;
  hal::Datagram d;
  while (src.next(d) == hal::PacketSource::Status::kPacket) {
    s.first_s = std::min(s.first_s, d.stamp_s);
    s.last_s = std::max(s.last_s, d.stamp_s);
  }
  return s;
}
void print_latency(const char* what, std::vector<std::int64_t> v) {
  if (v.empty()) return;
  std::sort(v.begin(), v.end());
  std::printf("%s publish-to-take latency over %zu samples: median %.3f ms, max %.3f ms\n", what,
              v.size(), v[v.size() / 2] * 1e-6, v.back() * 1e-6);
}

// A PointCloud2 field's byte offset, or -1 when absent or not of `datatype`.
int field_offset(const sensor_msgs_msg_dds__PointCloud2_& c, const char* name, int datatype) {
  for (std::uint32_t i = 0; i < c.fields._length; ++i) {
    const auto& f = c.fields._buffer[i];
    if (std::string(f.name) == name && f.datatype == datatype && f.count == 1) {
      return static_cast<int>(f.offset);
    }
  }
  return -1;
}
float float_at(const sensor_msgs_msg_dds__PointCloud2_& c, std::uint32_t point, int offset) {
  float v = 0.0f;
  std::memcpy(&v, c.data._buffer + point * c.point_step + offset, sizeof v);
  return v;
}

// What the scan and rollout clouds showed, checked after the run.
struct CloudChecks {
  std::uint32_t scans = 0, scan_max_width = 0;
  bool scan_layout_ok = true;
  std::uint32_t rollout_sets = 0;
  bool rollouts_ok = true;
  std::string why;  // the first problem seen

  void fail(bool& flag, const std::string& what) {
    if (flag && why.empty()) why = what;
    flag = false;
  }
  void scan(const sensor_msgs_msg_dds__PointCloud2_& c) {
    ++scans;
    scan_max_width = std::max(scan_max_width, c.width);
    const int x = field_offset(c, "x", 7), y = field_offset(c, "y", 7), z = field_offset(c, "z", 7);
    if (std::string(c.header.frame_id) != "odom" || c.height != 1 || x < 0 || y < 0 || z < 0 ||
        c.data._length != c.width * c.point_step || c.width == 0) {
      fail(scan_layout_ok, "scan layout");
      return;
    }
    for (std::uint32_t i = 0; i < c.width; ++i) {
      if (!std::isfinite(float_at(c, i, x)) || !std::isfinite(float_at(c, i, y)) ||
          !std::isfinite(float_at(c, i, z))) {
        fail(scan_layout_ok, "non-finite scan point");
      }
    }
  }
  // Rollouts of `per` points each, from the robot's pose (x0, y0).
  void rollouts(const sensor_msgs_msg_dds__PointCloud2_& c, std::uint32_t count, std::uint32_t per,
                double x0, double y0) {
    ++rollout_sets;
    const int x = field_offset(c, "x", 7), y = field_offset(c, "y", 7);
    const int cost = field_offset(c, "cost", 7), k = field_offset(c, "rollout_index", 6);
    if (std::string(c.header.frame_id) != "odom" || x < 0 || y < 0 || cost < 0 || k < 0 ||
        c.width != count * per || c.data._length != c.width * c.point_step) {
      fail(rollouts_ok, "rollout layout: width " + std::to_string(c.width));
      return;
    }
    for (std::uint32_t r = 0; r < count; ++r) {
      const std::uint32_t first = r * per;
      if (std::abs(float_at(c, first, x) - x0) > 1e-3 ||
          std::abs(float_at(c, first, y) - y0) > 1e-3) {
        fail(rollouts_ok, "a rollout does not start at the robot");
      }
      std::uint32_t k0 = 0, ki = 0;
      std::memcpy(&k0, c.data._buffer + first * c.point_step + k, 4);
      for (std::uint32_t i = first; i < first + per; ++i) {
        std::memcpy(&ki, c.data._buffer + i * c.point_step + k, 4);
        if (ki != k0 || !std::isfinite(float_at(c, i, x)) || !std::isfinite(float_at(c, i, y)) ||
            !std::isfinite(float_at(c, i, cost))) {
          fail(rollouts_ok, "rollout points mixed or non-finite");
        }
      }
    }
  }
};

TEST(DdsLoopback, OdometryAndGoalInMapPlanCmdStatusAndDiagnosticsOut) {
  RAMP_REQUIRE_SHARED("data/lidar/mrpt_sample_velodyne_vlp16_gps.pcap");
  const char* uri = std::getenv("CYCLONEDDS_URI");
  ASSERT_NE(uri, nullptr) << "run through ctest: DDS must stay on loopback";
  // A domain of its own (per process id, not random) so parallel tests never meet.
  const int domain = 100 + static_cast<int>(getpid() % 100);
  std::string cfg = read_file(std::string(RAMP_SOURCE_DIR) + "/config/sim.yaml");
  replace(cfg, "  domain_id: 0", "  domain_id: " + std::to_string(domain));
  replace(cfg, "  samples: 8192", "  samples: 1024");      // light: the machine is shared
  replace(cfg, "  slice_deg: 90.0", "  slice_deg: 30.0");  // slices well inside lidar_timeout_s
  // 1024 samples, 10 s at 20 Hz = 200 steps: 8 rollouts of 200 / 20 + 1 = 11 points.
  constexpr std::uint32_t kRollouts = 8, kRolloutPoints = 11, kScanDecimation = 10;
  replace(cfg, "  scan_rate_hz: 0.0", "  scan_rate_hz: 5.0");
  replace(cfg, "  scan_decimation: 10", "  scan_decimation: " + std::to_string(kScanDecimation));
  replace(cfg, "  rollouts_rate_hz: 0.0", "  rollouts_rate_hz: 5.0");
  replace(cfg, "  rollouts_count: 32", "  rollouts_count: " + std::to_string(kRollouts));
  replace(cfg, "  rollouts_step_stride: 5", "  rollouts_step_stride: 20");
  const std::string dir = ::testing::TempDir();
  const std::string cfg_path = dir + "/ramp_dds_e2e.yaml", log_path = dir + "/ramp_dds_e2e.log";
  std::ofstream(cfg_path) << cfg;

  Participant p(domain, uri, "");
  const QosSpec q{.reliable = true, .transient_local = false, .depth = 10};
  const QosSpec latched{.reliable = true, .transient_local = true, .depth = 1};
  const auto status = make_reader(p, &ramp_msgs_msg_dds__Status__desc, "ramp/status", q);
  const auto map = make_reader(p, &nav_msgs_msg_dds__OccupancyGrid__desc, "ramp/map", latched);
  const auto plan = make_reader(p, &nav_msgs_msg_dds__Path__desc, "ramp/plan", q);
  const auto cmd = make_reader(p, &ramp_msgs_msg_dds__WheelCommand__desc, "ramp/cmd", q);
  const auto diag =
      make_reader(p, &diagnostic_msgs_msg_dds__DiagnosticArray__desc, "diagnostics", q);
  const auto scan = make_reader(p, &sensor_msgs_msg_dds__PointCloud2__desc, "ramp/scan", latched);
  const auto rollouts =
      make_reader(p, &sensor_msgs_msg_dds__PointCloud2__desc, "ramp/rollouts", latched);
  CloudChecks clouds;
  const auto odom = make_writer(p, &nav_msgs_msg_dds__Odometry__desc, "odom", q);
  const auto goal = make_writer(p, &geometry_msgs_msg_dds__PoseStamped__desc, "goal_pose", q);

  // 0.05 x real time: the 0.4 s capture lasts about 8 s.
  const std::string pcap = test::shared_path("data/lidar/mrpt_sample_velodyne_vlp16_gps.pcap");
  const pid_t pid =
      spawn_logged({RAMP_BINARY, "replay", "--config", cfg_path, "--pcap", pcap, "--sensor",
                    "vlp16", "--rate", "0.05", "--status-period-s", "0.5"},
                   log_path);
  ASSERT_GT(pid, 0);

  char odom_frame[] = "odom", base_frame[] = "base_link";
  double lidar_stamp_s = 0.0, odom_stamp_s = 0.0, status_x_m = NAN;
  bool goal_seen = false, map_ok = false, plan_ok = false, diag_ok = false;
  std::uint64_t odom_accepted = 0, cmds = 0;
  int exited = 0, child_status = 0;
  std::vector<std::int64_t> status_latency, map_latency;
  // Every header stamp ramp wrote, by topic, and the odometry stamps sent.
  std::map<std::string, std::vector<double>> stamps;
  std::set<std::int64_t> odom_sent_us;
  std::vector<std::pair<double, double>> status_stamps;  // header, odom_stamp_s
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  for (int tick = 0; std::chrono::steady_clock::now() < deadline; ++tick) {
    take_all<ramp_msgs_msg_dds__Status_>(status.entity, [&](const auto& s, std::int64_t age) {
      status_latency.push_back(age);
      stamps["status"].push_back(stamp_s(s.header.stamp));
      if (s.odom_stamp_s > 0.0) status_stamps.emplace_back(stamp_s(s.header.stamp), s.odom_stamp_s);
      lidar_stamp_s = s.lidar_stamp_s;
      goal_seen = goal_seen || (s.goal_active && std::abs(s.goal_x_m - 8.0) < 1e-9);
      status_x_m = s.x_m;
      for (std::uint32_t i = 0; i < s.counters._length; ++i) {
        if (std::string(s.counters._buffer[i].name) == "odom.accepted") {
          odom_accepted = s.counters._buffer[i].value;
        }
      }
    });
    take_all<nav_msgs_msg_dds__OccupancyGrid_>(map.entity, [&](const auto& m, std::int64_t age) {
      map_latency.push_back(age);
      stamps["map"].push_back(stamp_s(m.header.stamp));
      std::uint32_t free_cells = 0;
      for (std::uint32_t i = 0; i < m.data._length; ++i) free_cells += m.data._buffer[i] == 0;
      map_ok = map_ok || (m.info.width > 0 && m.data._length == m.info.width * m.info.height &&
                          free_cells > 0 && std::string(m.header.frame_id) == "odom");
    });
    take_all<nav_msgs_msg_dds__Path_>(plan.entity, [&](const auto& m) {
      plan_ok |= m.poses._length > 1;
      stamps["plan"].push_back(stamp_s(m.header.stamp));
    });
    take_all<ramp_msgs_msg_dds__WheelCommand_>(cmd.entity, [&](const auto& m) {
      ++cmds;
      stamps["cmd"].push_back(stamp_s(m.header.stamp));
    });
    take_all<diagnostic_msgs_msg_dds__DiagnosticArray_>(diag.entity, [&](const auto& m) {
      diag_ok |= m.status._length >= 5;
      stamps["diagnostics"].push_back(stamp_s(m.header.stamp));
    });
    take_all<sensor_msgs_msg_dds__PointCloud2_>(scan.entity, [&](const auto& c) {
      clouds.scan(c);
      stamps["scan"].push_back(stamp_s(c.header.stamp));
    });
    take_all<sensor_msgs_msg_dds__PointCloud2_>(rollouts.entity, [&](const auto& c) {
      clouds.rollouts(c, kRollouts, kRolloutPoints, 0.5, 0.0);
      stamps["rollouts"].push_back(stamp_s(c.header.stamp));
    });

    // Odometry in the LiDAR's clock (what the status says it is at), ~20 Hz.
    if (lidar_stamp_s > 0.0 && tick % 10 == 0) {
      odom_stamp_s = std::max(odom_stamp_s + 1e-3, lidar_stamp_s);
      nav_msgs_msg_dds__Odometry_ o{};
      o.header.stamp = to_time(odom_stamp_s);
      odom_sent_us.insert(std::llround(stamp_s(o.header.stamp) * 1e6));
      o.header.frame_id = odom_frame;
      o.child_frame_id = base_frame;
      o.pose.pose.position = {0.5, 0.0, 0.0};
      o.pose.pose.orientation = {0.0, 0.0, 0.0, 1.0};
      ASSERT_GE(dds_write(odom.entity, &o), 0);
      if (!goal_seen && tick % 100 == 0) {
        geometry_msgs_msg_dds__PoseStamped_ g{};
        g.header.frame_id = odom_frame;
        g.pose.position = {8.0, 0.0, 0.0};
        g.pose.orientation = {0.0, 0.0, 0.0, 1.0};
        ASSERT_GE(dds_write(goal.entity, &g), 0);
      }
    }
    const bool done = goal_seen && map_ok && plan_ok && diag_ok && cmds > 0 && odom_accepted > 0 &&
                      std::abs(status_x_m - 0.5) < 1e-9 && clouds.scans > 0 &&
                      clouds.rollout_sets > 0;
    if (done) break;
    exited = waitpid(pid, &child_status, WNOHANG);
    if (exited == pid) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (exited != pid) {
    kill(pid, SIGINT);
    ASSERT_EQ(waitpid(pid, &child_status, 0), pid);
  }
  // Includes up to one 5 ms poll period of this loop: an upper bound.
  print_latency("status", status_latency);
  print_latency("map", map_latency);
  std::printf("scan clouds %u (widest %u points), rollout clouds %u\n", clouds.scans,
              clouds.scan_max_width, clouds.rollout_sets);
  const std::string log = read_file(log_path);
  EXPECT_TRUE(WIFEXITED(child_status) && WEXITSTATUS(child_status) == 0) << log;
  EXPECT_TRUE(map_ok) << "no OccupancyGrid with free cells\n" << log;
  EXPECT_TRUE(goal_seen) << "the status never showed the published goal\n" << log;
  EXPECT_GT(odom_accepted, 0u) << log;
  EXPECT_NEAR(status_x_m, 0.5, 1e-9) << "the pose is not the published odometry\n" << log;
  EXPECT_GT(cmds, 0u) << log;
  EXPECT_TRUE(plan_ok) << "no Path\n" << log;
  EXPECT_TRUE(diag_ok) << log;
  // A VLP-16 turn has at most 16 lasers x 1808 firings x 2 returns.
  EXPECT_GT(clouds.scans, 0u) << "no scan PointCloud2\n" << log;
  EXPECT_LE(clouds.scan_max_width, 16u * 1808u * 2u / kScanDecimation + 1u);
  EXPECT_TRUE(clouds.scan_layout_ok) << clouds.why;
  EXPECT_GT(clouds.rollout_sets, 0u) << "no rollouts PointCloud2\n" << log;
  EXPECT_TRUE(clouds.rollouts_ok) << clouds.why;

  // Stamps in the data's clock (docs/topics.md "Stamps"): the capture's, as
  // odometry here is stamped in it too; never this machine's clocks.
  const Span span = capture_span(pcap);
  for (const char* topic : {"map", "scan"}) {
    ASSERT_FALSE(stamps[topic].empty()) << topic;
    for (double t : stamps[topic]) {
      EXPECT_TRUE(span.holds(t)) << std::fixed << topic << " stamped " << t
                                 << " s, outside the capture [" << span.first_s << ", "
                                 << span.last_s << "]";
    }
  }
  // What a control cycle made carries the pose it planned from: an odometry
  // stamp sent (or, before the first, the newest scan's start: the capture's).
  for (const char* topic : {"plan", "cmd", "status", "diagnostics", "rollouts"}) {
    ASSERT_FALSE(stamps[topic].empty()) << topic;
    for (double t : stamps[topic]) {
      const bool sent = odom_sent_us.count(std::llround(t * 1e6)) > 0;
      EXPECT_TRUE(sent || span.holds(t)) << std::fixed << topic << " stamped " << t << " s";
    }
  }
  ASSERT_FALSE(status_stamps.empty());
  for (const auto& [header_s, odom_s] : status_stamps) EXPECT_NEAR(header_s, odom_s, 1e-6);
}

}  // namespace
}  // namespace ramp::app::dds
