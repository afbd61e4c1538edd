// Settings of the app layer itself: DDS, watchdogs, real-time runtime.
#pragma once

#include <array>
#include <string>
#include <string_view>

#include "ramp/core/param_schema.hpp"

namespace ramp::app {

// Whose odometry is taken: the first writer of the odometry topic that gives a
// sample the gate accepts (its DDS publication handle), or anyone's.
enum class OdomWriterPolicy { kFirstWriter, kAny };
inline constexpr core::ChoiceNames<OdomWriterPolicy, 2> kOdomWriterPolicyNames{
    {{"first_writer", OdomWriterPolicy::kFirstWriter}, {"any", OdomWriterPolicy::kAny}}};

// DDS Security (OMG DDS Security 1.1, Cyclone's builtin plugins): the
// documents of ramp's own participant, as file paths (docs/safety.md
// "Authenticated DDS"; scripts/security makes them). All empty: none given
// here (Cyclone's own <Security> section of the DDS configuration may still
// give them). One table describes each file: its key, the participant QoS
// property Cyclone takes it as, and its meaning; the schema, the check and
// the participant walk it.
struct DdsSecurityParams {
  std::string identity_ca;
  std::string identity_certificate;
  std::string private_key;
  std::string permissions_ca;
  std::string governance;
  std::string permissions;

  struct File {
    std::string_view key;
    std::string_view property;  // DDS Security's name of the participant property
    std::string DdsSecurityParams::*path;
    std::string_view doc;
  };
  static constexpr std::array<File, 6> kFiles{{
      {"identity_ca", "dds.sec.auth.identity_ca", &DdsSecurityParams::identity_ca,
       "X.509 certificate (PEM) of the CA that signs the identities (empty: none)"},
      {"identity_certificate", "dds.sec.auth.identity_certificate",
       &DdsSecurityParams::identity_certificate, "ramp's identity certificate (PEM; empty: none)"},
      {"private_key", "dds.sec.auth.private_key", &DdsSecurityParams::private_key,
       "ramp's private key (PEM, unencrypted, readable by ramp only; empty: none)"},
      {"permissions_ca", "dds.sec.access.permissions_ca", &DdsSecurityParams::permissions_ca,
       "X.509 certificate (PEM) of the CA that signs governance and permissions (empty: none)"},
      {"governance", "dds.sec.access.governance", &DdsSecurityParams::governance,
       "governance document, S/MIME signed by the permissions CA (empty: none)"},
      {"permissions", "dds.sec.access.permissions", &DdsSecurityParams::permissions,
       "ramp's permissions document, S/MIME signed by the permissions CA (empty: none)"},
  }};

  template <class V>
  void visit(V& v) {
    for (const File& f : kFiles) {
      v.text(f.key, this->*f.path, f.doc);
    }
  }
  // Whether any file is given (then every one must be: settings.cc checks).
  [[nodiscard]] bool configured() const noexcept {
    for (const File& f : kFiles) {
      if (!(this->*f.path).empty()) return true;
    }
    return false;
  }
};

// DDS (Cyclone, ROS 2 wire conventions): inputs, telemetry, names, rates.
// Topic names are ROS 2 names without the leading slash; DDS sees "rt/<name>".
// Outputs are "<topic_prefix>/<name>" (rt/ramp/map, ...).
struct DdsParams {
  bool enabled = true;
  int domain_id = 0;
  std::string config_uri = "file://config/cyclonedds-loopback.xml";
  std::string topic_prefix = "ramp";
  std::string odom_topic = "odom";
  std::string goal_topic = "goal_pose";
  std::string cancel_topic = "ramp/cancel";
  std::string arm_topic = "ramp/arm";
  std::string diagnostics_topic = "diagnostics";
  std::string odom_frame_id = "odom";
  std::string base_frame_id = "base_link";
  double odom_max_age_s = 0.0;
  double odom_max_future_skew_s = 0.0;
  OdomWriterPolicy odom_writer_policy = OdomWriterPolicy::kFirstWriter;
  int pose_history_size = 256;
  bool goals_enabled = true;
  double goal_max_distance_m = 1000.0;  // well beyond the map: far goals are headed for
  double map_rate_hz = 2.0;
  double plan_rate_hz = 10.0;
  double cmd_rate_hz = 20.0;
  double status_rate_hz = 2.0;
  int qos_depth = 10;
  double scan_rate_hz = 0.0;  // 0: rt/ramp/scan off
  int scan_decimation = 10;
  int scan_max_points = 20000;
  double rollouts_rate_hz = 0.0;  // 0: rt/ramp/rollouts off
  int rollouts_count = 32;
  int rollouts_step_stride = 5;
  DdsSecurityParams security;
  bool require_security = false;

  template <class V>
  void visit(V& v) {
    v.value("enabled", enabled, false, true, "", "publish telemetry and take odometry/goals");
    v.value("domain_id", domain_id, 0, 232, "", "DDS domain (ROS_DOMAIN_ID)");
    v.text("config_uri", config_uri,
           "Cyclone XML used when CYCLONEDDS_URI is unset (never Cyclone's multicast default)");
    v.section("security", security);
    v.value("require_security", require_security, false, true, "",
            "refuse to start unless DDS Security is on (dds.security, or the Security section "
            "of the Cyclone configuration)");
    v.text("topic_prefix", topic_prefix, "ROS 2 namespace of every output topic");
    v.text("odom_topic", odom_topic, "nav_msgs/Odometry input (base_link in odom)");
    v.text("goal_topic", goal_topic, "geometry_msgs/PoseStamped goal input (RViz 2D Goal Pose)");
    v.text("cancel_topic", cancel_topic, "std_msgs/Empty: drop the goal and stop");
    v.text("arm_topic", arm_topic,
           "std_msgs/Empty: re-arm after a latched wheel fault (its cause must be gone)");
    v.text("diagnostics_topic", diagnostics_topic, "diagnostic_msgs/DiagnosticArray output");
    v.text("odom_frame_id", odom_frame_id, "frame of odometry poses and goals");
    v.text("base_frame_id", base_frame_id, "child frame of the odometry");
    v.value("odom_max_age_s", odom_max_age_s, 0.0, 60.0, "s",
            "reject odometry whose header stamp is older than this against the system clock "
            "(0: off, for simulated or replayed time)");
    v.value("odom_max_future_skew_s", odom_max_future_skew_s, 0.0, 60.0, "s",
            "reject odometry whose header stamp is later than the system clock plus this "
            "(0: off, for simulated or replayed time)");
    v.choice("odom_writer_policy", odom_writer_policy, kOdomWriterPolicyNames,
             "first_writer: the first writer whose sample is accepted is the source, others are "
             "refused until it is silent for watchdog.pose_timeout_s; any: every writer");
    v.value("pose_history_size", pose_history_size, 8, 65536, "samples",
            "odometry samples kept for deskew (size for >= 1 s at the odometry rate)");
    v.value("goals_enabled", goals_enabled, false, true, "",
            "take goals from the DDS domain (false: only --goal)");
    v.value("goal_max_distance_m", goal_max_distance_m, 0.0, 100000.0, "m",
            "reject goals farther than this from the robot; beyond the map the planner heads for "
            "the goal, its time-to-go on the remaining distance (0: half the map size)");
    v.value("map_rate_hz", map_rate_hz, 0.0, 20.0, "Hz", "OccupancyGrid and terrain rate (0: off)");
    v.value("plan_rate_hz", plan_rate_hz, 0.0, 100.0, "Hz", "Path and plan rate (0: off)");
    v.value("cmd_rate_hz", cmd_rate_hz, 0.0, 100.0, "Hz", "wheel command and Twist rate (0: off)");
    v.value("status_rate_hz", status_rate_hz, 0.0, 50.0, "Hz", "status and diagnostics rate");
    v.value("qos_depth", qos_depth, 1, 1000, "samples", "keep-last depth of every topic");
    v.value("scan_rate_hz", scan_rate_hz, 0.0, 20.0, "Hz",
            "PointCloud2 of the latest assembled scan, odom frame (0: off)");
    v.value("scan_decimation", scan_decimation, 1, 1000, "points",
            "keep every n-th point of the scan");
    v.value("scan_max_points", scan_max_points, 1, 1000000, "points",
            "points per scan message at most (the rest is dropped and counted)");
    v.value("rollouts_rate_hz", rollouts_rate_hz, 0.0, 20.0, "Hz",
            "PointCloud2 of sampled MPPI rollouts, odom frame (0: off)");
    v.value("rollouts_count", rollouts_count, 1, 4096, "rollouts",
            "rollouts per message, evenly spaced over the samples (at most planner.samples)");
    v.value("rollouts_step_stride", rollouts_step_stride, 1, 1000, "steps",
            "keep every n-th state of each rollout (and its start)");
  }
  // How far from the robot a goal is taken (goal_max_distance_m; 0: half the map).
  [[nodiscard]] double goal_reach_m(double map_size_m) const noexcept {
    return goal_max_distance_m > 0.0 ? goal_max_distance_m : 0.5 * map_size_m;
  }
};

struct WatchdogParams {
  double pose_timeout_s = 0.2;
  double lidar_timeout_s = 0.5;
  double map_timeout_s = 0.5;
  double goal_timeout_s = 0.0;  // 0: goals do not expire
  double stop_decel_mps2 = 2.0;
  double odom_jump_m = 0.5;         // 0: no jump check
  double odom_jump_resume_s = 0.5;  // 0: a jump holds the robot until restart
  // Wheel driver faults (app/runtime/drive_faults.hpp).
  double fault_clear_s = 0.5;
  int bus_off_latch_count = 3;
  double bus_off_latch_window_s = 10.0;
  double wheel_speed_margin_mps = 0.5;
  double wheel_mismatch_mps = 1.5;  // 0: no check
  double wheel_mismatch_s = 1.0;
  bool on_bench = false;

  template <class V>
  void visit(V& v) {
    v.value("pose_timeout_s", pose_timeout_s, 0.01, 10.0, "s", "odometry older than this is stale");
    v.value("lidar_timeout_s", lidar_timeout_s, 0.05, 10.0, "s", "no scan for this long is stale");
    v.value("map_timeout_s", map_timeout_s, 0.05, 10.0, "s",
            "no new map from the mapper for this long is stale (a stalled mapper)");
    v.value("goal_timeout_s", goal_timeout_s, 0.0, 3600.0, "s",
            "a goal not reached this long after it arrived is dropped: controlled stop (0: never)");
    v.value("stop_decel_mps2", stop_decel_mps2, 0.1, 20.0, "m/s^2",
            "deceleration of the controlled stop (stale input, CAN or drive fault, odometry "
            "jump; no feasible plan brakes at vehicle.max_wheel_decel_mps2)");
    v.value("odom_jump_m", odom_jump_m, 0.0, 10.0, "m",
            "a pose this much farther from the previous one than the wheel speeds allow is an "
            "odometry jump: controlled stop (0: no check)");
    v.value("odom_jump_resume_s", odom_jump_resume_s, 0.0, 60.0, "s",
            "after a jump, odometry consistent this long clears the map and drives on (0: stay "
            "stopped until restart)");
    v.value("fault_clear_s", fault_clear_s, 0.0, 60.0, "s",
            "a wheel driver fault that does not latch clears once its cause has been gone this "
            "long");
    v.value("bus_off_latch_count", bus_off_latch_count, 1, 16, "",
            "this many CAN bus-off events within bus_off_latch_window_s latch the stop until "
            "re-armed (ramp/arm or SIGUSR1)");
    v.value("bus_off_latch_window_s", bus_off_latch_window_s, 0.1, 3600.0, "s",
            "the window of bus_off_latch_count");
    v.value("wheel_speed_margin_mps", wheel_speed_margin_mps, 0.0, 10.0, "m/s",
            "a measured wheel speed above vehicle.max_wheel_speed_mps plus this is implausible: "
            "controlled stop");
    v.value("wheel_mismatch_mps", wheel_mismatch_mps, 0.0, 20.0, "m/s",
            "a measured wheel speed this far from the command for wheel_mismatch_s: controlled "
            "stop (0: no check)");
    v.value("wheel_mismatch_s", wheel_mismatch_s, 0.0, 60.0, "s",
            "how long a wheel may stay wheel_mismatch_mps from its command");
    v.value("on_bench", on_bench, false, true, "",
            "the robot is on a bench, wheels off the ground: allows --static-pose with CAN");
  }
};

// The flight recorder (app/runtime/flight_recorder.hpp): the last
// duration_s of control cycles in a memory-mapped ring file that survives a
// crash or SIGKILL; read with `ramp recorder FILE`.
struct FlightRecorderParams {
  std::string path;  // "": off
  double duration_s = 300.0;

  template <class V>
  void visit(V& v) {
    v.text("path", path,
           "ring file of the last duration_s of control cycles, created at start-up ('': off; "
           "a path that cannot be written is reported and the robot runs without it)");
    v.value("duration_s", duration_s, 1.0, 3600.0, "s",
            "control cycles kept (at planner.rate_hz, 136 bytes each: 0.8 MB for 300 s at 20 Hz)");
  }
};

enum class RtMode { kOff, kBestEffort, kStrict };
inline constexpr core::ChoiceNames<RtMode, 3> kRtModeNames{
    {{"off", RtMode::kOff}, {"best-effort", RtMode::kBestEffort}, {"strict", RtMode::kStrict}}};

// The CAN traffic runs on the control thread (read / write each cycle), so
// the wheels have no thread, priority or CPU of their own.
struct RuntimeParams {
  RtMode rt_mode = RtMode::kBestEffort;
  int planner_priority = 80;
  int mapper_priority = 70;
  int lidar_priority = 85;
  int planner_workers_priority = 79;  // the planner's TBB workers, just below its thread
  int planner_cpu = -1;               // -1: no pinning
  int planner_workers_cpu_first = -1;
  int planner_workers_cpu_count = 0;
  int mapper_cpu = -1;
  int io_cpu = -1;
  int cpu_dma_latency_us = -1;  // -1: no request

  template <class V>
  void visit(V& v) {
    v.choice("rt_mode", rt_mode, kRtModeNames,
             "real-time set-up: strict fails when the machine refuses a step");
    v.value("planner_priority", planner_priority, 1, 99, "",
            "SCHED_FIFO priority of the control thread (planner, CAN read / write)");
    v.value("mapper_priority", mapper_priority, 1, 99, "", "SCHED_FIFO priority");
    v.value("lidar_priority", lidar_priority, 1, 99, "", "SCHED_FIFO priority");
    v.value("planner_workers_priority", planner_workers_priority, 0, 99, "",
            "SCHED_FIFO priority of the planner's TBB workers (0: SCHED_OTHER)");
    v.value("planner_cpu", planner_cpu, -1, 1023, "",
            "CPU the control thread (planner, CAN) is pinned to");
    v.value("planner_workers_cpu_first", planner_workers_cpu_first, -1, 1023, "",
            "first CPU of the planner's TBB workers (-1: no pinning)");
    v.value("planner_workers_cpu_count", planner_workers_cpu_count, 0, 1024, "",
            "CPUs first .. first + count - 1 for the planner's TBB workers");
    v.value("mapper_cpu", mapper_cpu, -1, 1023, "", "CPU the mapper thread is pinned to");
    v.value("io_cpu", io_cpu, -1, 1023, "", "CPU the LiDAR thread is pinned to");
    v.value("cpu_dma_latency_us", cpu_dma_latency_us, -1, 100000, "us",
            "hold /dev/cpu_dma_latency at this while running, keeping CPUs out of deep idle "
            "states (-1: no request)");
  }
};

}  // namespace ramp::app
