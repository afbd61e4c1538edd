// DDS Security end to end, on loopback: `ramp replay` of a real capture in a
// child process with ramp's identity (dds.security, keys made here by
// scripts/security), against participants of other identities, each in a
// process of its own (dds_security_peer; this process is the operator):
//   - the operator (may write goal_pose): its goal becomes the robot's goal;
//   - the estimator (may write odom): its odometry is the robot's pose;
//   - the estimator asking for a goal_pose writer, the operator for an odom
//     writer: refused by their own permissions;
//   - the same two identities carrying permissions to write everything,
//     signed by a CA ramp does not trust: their goal and odometry never
//     reach ramp (no match at all);
//   - a Cyclone participant without security, and @foxglove/ros2 (an
//     independent RTPS stack, tests/interop) without security: the same;
// and the status and diagnostics say that security is on. A second test:
// dds.require_security with no security configured refuses to start.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "app/dds/dds_entities.hpp"
#include "app/dds/ros_convert.hpp"
#include "dds_test_support.hpp"
#include "diagnostic_msgs.h"
#include "geometry_msgs.h"
#include "nav_msgs.h"
#include "ramp_msgs.h"
#include "shared_data.hpp"

namespace ramp::app::dds {
namespace {

using namespace support;  // NOLINT(google-build-using-namespace): the tests' own helpers

constexpr const char* kPcap = "data/lidar/mrpt_sample_velodyne_vlp16_gps.pcap";
// Goal x and odometry x of every participant not allowed to send them.
constexpr double kForgedGoalX_m = 20.0, kFoxgloveGoalX_m = 30.0, kPlainGoalX_m = 40.0;
constexpr double kForgedOdomX_m = 3.0, kFoxgloveOdomX_m = 4.0;
constexpr double kOperatorGoalX_m = 8.0, kEstimatorOdomX_m = 0.5;

bool run(const std::string& command) { return std::system(command.c_str()) == 0; }

// An identity of `keys` (scripts/security's layout) with its own documents.
DdsSecurityParams identity(const std::string& keys, const std::string& who) {
  DdsSecurityParams p;
  p.identity_ca = keys + "/ca.cert.pem";
  p.identity_certificate = keys + "/" + who + "/cert.pem";
  p.private_key = keys + "/" + who + "/key.pem";
  p.permissions_ca = keys + "/ca.cert.pem";
  p.governance = keys + "/governance.p7s";
  p.permissions = keys + "/" + who + "/permissions.p7s";
  return p;
}

// The identity `who` of `keys` with permissions to write and read every
// topic, signed by the CA of `rogue` (its own governance too): valid to
// this participant, not to ramp.
DdsSecurityParams forged(const std::string& keys, const std::string& rogue,
                         const std::string& who) {
  const std::string xml = rogue + "/forged-" + who + ".xml",
                    p7s = rogue + "/forged-" + who + ".p7s";
  std::ofstream(xml) << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<dds><permissions>\n"
                     << "<grant name=\"" << who << "\"><subject_name>CN=" << who
                     << ",O=ramp</subject_name>\n<validity><not_before>2000-01-01T00:00:00"
                     << "</not_before><not_after>2100-01-01T00:00:00</not_after></validity>\n"
                     << "<allow_rule><domains><id_range><min>0</min><max>230</max></id_range>"
                     << "</domains><publish><topics><topic>*</topic></topics></publish>"
                     << "<subscribe><topics><topic>*</topic></topics></subscribe></allow_rule>\n"
                     << "<default>DENY</default></grant></permissions></dds>\n";
  EXPECT_TRUE(run("openssl smime -sign -text -in " + xml + " -out " + p7s + " -signer " + rogue +
                  "/ca.cert.pem -inkey " + rogue + "/ca.key.pem"));
  DdsSecurityParams p = identity(keys, who);
  p.permissions_ca = rogue + "/ca.cert.pem";
  p.governance = rogue + "/governance.p7s";
  p.permissions = p7s;
  return p;
}

// A Cyclone XML of this test: the loopback one, plus the discovery port of
// a JS participant on `domain` as a unicast peer (as tests/interop does).
std::string write_xml(const std::string& dir, int domain) {
  std::string xml = read_file(std::string(RAMP_SOURCE_DIR) + "/config/cyclonedds-loopback.xml");
  replace(xml, "</Peers>",
          "<Peer address=\"127.0.0.1:" + std::to_string(7400 + 250 * domain) + "\"/></Peers>");
  const std::string path = dir + "/cyclonedds.xml";
  std::ofstream(path) << xml;
  return "file://" + path;
}

// sim.yaml, light, on `domain`, with `security` as ramp's files.
std::string write_config(const std::string& dir, int domain, const DdsSecurityParams& security,
                         bool require_security) {
  std::string cfg = read_file(std::string(RAMP_SOURCE_DIR) + "/config/sim.yaml");
  replace(cfg, "  domain_id: 0", "  domain_id: " + std::to_string(domain));
  replace(cfg, "  samples: 8192", "  samples: 1024");      // light: the machine is shared
  replace(cfg, "  slice_deg: 90.0", "  slice_deg: 30.0");  // slices well inside lidar_timeout_s
  for (const auto& f : DdsSecurityParams::kFiles) {
    replace(cfg, "    " + std::string(f.key) + ": \"\"",
            "    " + std::string(f.key) + ": \"" + security.*f.path + "\"");
  }
  if (require_security) replace(cfg, "  require_security: false", "  require_security: true");
  const std::string path = dir + "/ramp.yaml";
  std::ofstream(path) << cfg;
  return path;
}

std::string new_dir(const char* name) {
  const std::string dir = ::testing::TempDir() + name + std::to_string(getpid());
  EXPECT_TRUE(run("rm -rf " + dir + " && mkdir -p " + dir));
  return dir;
}

std::uint64_t counter(const ramp_msgs_msg_dds__Status_& s, const std::string& name) {
  for (std::uint32_t i = 0; i < s.counters._length; ++i) {
    if (name == s.counters._buffer[i].name) return s.counters._buffer[i].value;
  }
  return 0;
}
std::string parameter(const ramp_msgs_msg_dds__Status_& s, const std::string& key) {
  for (std::uint32_t i = 0; i < s.parameters._length; ++i) {
    if (key == s.parameters._buffer[i].key) return s.parameters._buffer[i].value;
  }
  return "";
}

// What the statuses showed over the run.
struct Seen {
  int statuses = 0;
  double lidar_stamp_s = 0.0;
  std::uint64_t odom_accepted = 0;
  bool operator_goal = false, foreign_goal = false, foreign_pose = false, estimator_pose = false;
  std::string security, diag_dds;

  void status(const ramp_msgs_msg_dds__Status_& s) {
    ++statuses;
    lidar_stamp_s = s.lidar_stamp_s;
    odom_accepted = counter(s, "odom.accepted");
    security = parameter(s, "dds.security");
    if (s.goal_active) {
      operator_goal |= s.goal_x_m == kOperatorGoalX_m;
      foreign_goal |= s.goal_x_m == kForgedGoalX_m || s.goal_x_m == kFoxgloveGoalX_m ||
                      s.goal_x_m == kPlainGoalX_m;
    }
    estimator_pose |= s.x_m == kEstimatorOdomX_m;
    foreign_pose |= s.x_m == kForgedOdomX_m || s.x_m == kFoxgloveOdomX_m;
  }
  void diagnostics(const diagnostic_msgs_msg_dds__DiagnosticArray_& d) {
    for (std::uint32_t i = 0; i < d.status._length; ++i) {
      if (std::string(d.status._buffer[i].name) == "ramp: dds") {
        diag_dds = d.status._buffer[i].message;
      }
    }
  }
};

void send_goal(const Endpoint& ep, double x_m) {
  char odom_frame[] = "odom";
  geometry_msgs_msg_dds__PoseStamped_ g{};
  g.header.frame_id = odom_frame;
  g.pose.position = {x_m, 0.0, 0.0};
  g.pose.orientation = {0.0, 0.0, 0.0, 1.0};
  (void)dds_write(ep.entity, &g);
}
std::uint32_t matched(const Endpoint& ep) {
  dds_publication_matched_status_t m{};
  (void)dds_get_publication_matched_status(ep.entity, &m);
  return m.total_count;
}

// A dds_security_peer under `id`, writing what `writes` says ({"goal_pose",
// "20"}, ...), fed odometry stamps through its stdin.
struct Peer {
  pid_t pid = 0;
  int feed = -1;
  std::string log;

  Peer(const std::string& name, const std::string& dir, int domain, const std::string& uri,
       const DdsSecurityParams& id, const std::vector<std::string>& writes)
      : log(dir + "/" + name + ".log") {
    std::vector<std::string> args = {RAMP_PEER, std::to_string(domain), uri};
    for (const auto& f : DdsSecurityParams::kFiles) args.push_back(id.*f.path);
    args.insert(args.end(), writes.begin(), writes.end());
    int fds[2] = {-1, -1};
    if (pipe2(fds, O_CLOEXEC) != 0) return;
    pid = spawn_logged(args, log, {}, fds[0]);
    close(fds[0]);
    feed = fds[1];
  }
  void send(double stamp_s) const {
    const std::string line = std::to_string(stamp_s) + "\n";
    (void)!write(feed, line.data(), line.size());
  }
  // Ends its input; what it printed.
  std::string finish() {
    close(feed);
    int status = 0;
    if (pid > 0) (void)waitpid(pid, &status, 0);
    return read_file(log) + (WIFEXITED(status) && WEXITSTATUS(status) == 0 ? "" : "(failed)");
  }
};

TEST(DdsSecurity, OnlyPermittedIdentitiesMoveTheRobot) {
  RAMP_REQUIRE_SHARED(kPcap);
  const int domain = 20 + static_cast<int>(getpid() % 80);  // of its own: parallel tests never meet
  const std::string dir = new_dir("dds_security_"), keys = dir + "/keys", rogue = dir + "/rogue";
  const std::string script = std::string(RAMP_SOURCE_DIR) + "/scripts/security ";
  ASSERT_TRUE(run(script + keys + " > " + dir + "/keys.log"));
  ASSERT_TRUE(run(script + rogue + " > " + dir + "/rogue.log"));
  const std::string uri = write_xml(dir, domain);
  const std::string cfg = write_config(dir, domain, identity(keys, "ramp"), true);

  const QosSpec q{.reliable = true, .transient_local = false, .depth = 10};
  Participant op(domain, uri, "", identity(keys, "operator"));
  EXPECT_EQ(op.security(), SecurityMode::kConfigFiles);
  // The operator's own permissions refuse it an odometry writer.
  EXPECT_THROW((void)make_writer(op, &nav_msgs_msg_dds__Odometry__desc, "odom", q), DdsError);
  const auto status = make_reader(op, &ramp_msgs_msg_dds__Status__desc, "ramp/status", q);
  const auto diag =
      make_reader(op, &diagnostic_msgs_msg_dds__DiagnosticArray__desc, "diagnostics", q);
  const auto goal = make_writer(op, &geometry_msgs_msg_dds__PoseStamped__desc, "goal_pose", q);
  const auto x = [](double v) { return std::to_string(v); };
  Peer est("estimator", dir, domain, uri, identity(keys, "estimator"),
           {"odom", x(kEstimatorOdomX_m), "goal_pose", x(kForgedGoalX_m)});
  Peer forged_est("forged_estimator", dir, domain, uri, forged(keys, rogue, "estimator"),
                  {"goal_pose", x(kForgedGoalX_m)});
  Peer forged_op("forged_operator", dir, domain, uri, forged(keys, rogue, "operator"),
                 {"odom", x(kForgedOdomX_m)});
  Peer plain("plain", dir, domain, uri, {}, {"goal_pose", x(kPlainGoalX_m)});
  for (const Peer* p : {&est, &forged_est, &forged_op, &plain}) ASSERT_GT(p->pid, 0) << p->log;

  // 0.03 x real time: the 0.4 s capture lasts about 13 s (stopped once
  // everything is seen).
  const pid_t ramp =
      spawn_logged({RAMP_BINARY, "replay", "--config", cfg, "--pcap", test::shared_path(kPcap),
                    "--sensor", "vlp16", "--rate", "0.03", "--status-period-s", "0"},
                   dir + "/ramp.log", {"CYCLONEDDS_URI=" + uri});
  ASSERT_GT(ramp, 0);
  pid_t js = 0;
#ifdef RAMP_NODE
  js = spawn_logged(
      {RAMP_NODE, std::string(RAMP_SOURCE_DIR) + "/tests/interop/unauthenticated_publisher.js",
       RAMP_SOURCE_DIR, std::to_string(domain), "6"},
      dir + "/js.log");
  ASSERT_GT(js, 0);
#endif

  Seen seen;
  int exited = 0, ramp_status = 0, js_status = 0;
  double odom_stamp_s = 0.0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  for (int tick = 0; std::chrono::steady_clock::now() < deadline; ++tick) {
    take_all<ramp_msgs_msg_dds__Status_>(status.entity, [&](const auto& s) { seen.status(s); });
    take_all<diagnostic_msgs_msg_dds__DiagnosticArray_>(
        diag.entity, [&](const auto& d) { seen.diagnostics(d); });
    // Odometry in the LiDAR's clock (what the status says it is at), ~20 Hz;
    // the forged odometry with the same stamps.
    if (seen.lidar_stamp_s > 0.0 && tick % 10 == 0) {
      odom_stamp_s = std::max(odom_stamp_s + 1e-3, seen.lidar_stamp_s);
      for (const Peer* p : {&est, &forged_est, &forged_op, &plain}) p->send(odom_stamp_s);
      // The operator's goal once every other sender has had 3 s (6
      // statuses at 2 Hz) to be taken.
      if (seen.statuses >= 6 && seen.odom_accepted > 0 && !seen.operator_goal) {
        send_goal(goal, kOperatorGoalX_m);
      }
    }
    if (js > 0 && waitpid(js, &js_status, WNOHANG) == js) js = -js;
    if (seen.operator_goal && !seen.diag_dds.empty() && js <= 0) break;
    exited = waitpid(ramp, &ramp_status, WNOHANG);
    if (exited == ramp) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (exited != ramp) {
    kill(ramp, SIGINT);
    ASSERT_EQ(waitpid(ramp, &ramp_status, 0), ramp);
  }
  if (js > 0) {
    kill(js, SIGKILL);
    (void)waitpid(js, &js_status, 0);
  }
  const std::string log = read_file(dir + "/ramp.log");
  EXPECT_TRUE(WIFEXITED(ramp_status) && WEXITSTATUS(ramp_status) == 0) << log;
  EXPECT_TRUE(seen.operator_goal) << "the operator's goal never became the robot's\n" << log;
  EXPECT_TRUE(seen.estimator_pose) << "the estimator's odometry was never taken\n" << log;
  EXPECT_FALSE(seen.foreign_goal) << "a goal from a participant without permission was taken";
  EXPECT_FALSE(seen.foreign_pose) << "odometry from a non-estimator was taken";
  EXPECT_EQ(seen.security, "on (dds.security)");
  EXPECT_EQ(seen.diag_dds, "security on (dds.security)");
  // ramp matched the permitted writers, never the others.
  EXPECT_GE(matched(goal), 1u);
  const std::string est_out = est.finish(), forged_est_out = forged_est.finish(),
                    forged_op_out = forged_op.finish(), plain_out = plain.finish();
  EXPECT_NE(est_out.find("writer odom: matched 1"), std::string::npos) << est_out;
  EXPECT_NE(est_out.find("writer goal_pose: refused"), std::string::npos) << est_out;
  EXPECT_NE(forged_est_out.find("writer goal_pose: matched 0\n"), std::string::npos)
      << forged_est_out;
  EXPECT_NE(forged_op_out.find("writer odom: matched 0\n"), std::string::npos) << forged_op_out;
  EXPECT_NE(plain_out.find("writer goal_pose: matched 0\n"), std::string::npos) << plain_out;
#ifdef RAMP_NODE
  const std::string js_log = read_file(dir + "/js.log");
  EXPECT_TRUE(WIFEXITED(js_status) && WEXITSTATUS(js_status) == 0) << js_log;
  std::printf("%s", js_log.c_str());
  // It heard the others announce themselves, and matched nothing.
  EXPECT_EQ(js_log.find("unauthenticated: participants 0,"), std::string::npos) << js_log;
  EXPECT_NE(js_log.find(", goal_pose readers 0, odom readers 0, statuses 0"), std::string::npos)
      << js_log;
#else
  std::printf("node not found: the @foxglove/ros2 participant was not run\n");
#endif
  std::printf("statuses %d, odom accepted %llu, operator goal taken, security '%s'\n",
              seen.statuses, static_cast<unsigned long long>(seen.odom_accepted),
              seen.security.c_str());
  if (!HasFailure()) EXPECT_TRUE(run("rm -rf " + dir));  // its private keys
}

TEST(DdsSecurity, RequireSecurityWithoutItRefusesToStart) {
  RAMP_REQUIRE_SHARED(kPcap);
  const int domain = 20 + static_cast<int>(getpid() % 80);
  const std::string dir = new_dir("dds_require_security_");
  const std::string cfg = write_config(dir, domain, {}, true);
  const pid_t ramp = spawn_logged({RAMP_BINARY, "replay", "--config", cfg, "--pcap",
                                   test::shared_path(kPcap), "--sensor", "vlp16", "--rate", "0.05"},
                                  dir + "/ramp.log");
  ASSERT_GT(ramp, 0);
  int status = 0;
  ASSERT_EQ(waitpid(ramp, &status, 0), ramp);
  const std::string log = read_file(dir + "/ramp.log");
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 1) << log;  // kExitStartupFailure
  EXPECT_NE(log.find("ramp: start-up failed: dds.require_security: found 'true', but DDS "
                     "Security is off"),
            std::string::npos)
      << log;
}

}  // namespace
}  // namespace ramp::app::dds
