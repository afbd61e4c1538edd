// Settings of the app layer itself: DDS, watchdogs, real-time runtime.
#pragma once

#include <string>

#include "ramp/core/param_schema.hpp"

namespace ramp::app {

struct DdsParams {
  bool enabled = true;
  int domain_id = 0;
  std::string config_uri = "file://config/cyclonedds-loopback.xml";
  std::string topic_prefix = "ramp";

  template <class V>
  void visit(V& v) {
    v.value("enabled", enabled, false, true, "", "publish telemetry and take odometry/goals");
    v.value("domain_id", domain_id, 0, 232, "", "DDS domain (ROS_DOMAIN_ID)");
    v.text("config_uri", config_uri, "CYCLONEDDS_URI used when the environment sets none");
    v.text("topic_prefix", topic_prefix, "ROS 2 namespace of every topic");
  }
};

struct WatchdogParams {
  double pose_timeout_s = 0.2;
  double lidar_timeout_s = 0.5;
  double goal_timeout_s = 0.0;  // 0: goals do not expire
  double can_timeout_s = 0.5;
  double stop_decel_mps2 = 2.0;

  template <class V>
  void visit(V& v) {
    v.value("pose_timeout_s", pose_timeout_s, 0.01, 10.0, "s", "odometry older than this is stale");
    v.value("lidar_timeout_s", lidar_timeout_s, 0.05, 10.0, "s", "no scan for this long is stale");
    v.value("goal_timeout_s", goal_timeout_s, 0.0, 3600.0, "s", "goal expiry (0: never)");
    v.value("can_timeout_s", can_timeout_s, 0.01, 10.0, "s", "no drive feedback for this long");
    v.value("stop_decel_mps2", stop_decel_mps2, 0.1, 20.0, "m/s^2",
            "deceleration of the controlled stop when inputs go stale");
  }
};

enum class RtMode { kOff, kBestEffort, kStrict };
inline constexpr core::ChoiceNames<RtMode, 3> kRtModeNames{
    {{"off", RtMode::kOff}, {"best-effort", RtMode::kBestEffort}, {"strict", RtMode::kStrict}}};

struct RuntimeParams {
  RtMode rt_mode = RtMode::kBestEffort;
  int planner_priority = 80;
  int mapper_priority = 70;
  int lidar_priority = 85;
  int can_priority = 90;
  int planner_cpu = -1;  // -1: no pinning
  int mapper_cpu = -1;
  int io_cpu = -1;

  template <class V>
  void visit(V& v) {
    v.choice("rt_mode", rt_mode, kRtModeNames,
             "real-time set-up: strict fails when the machine refuses a step");
    v.value("planner_priority", planner_priority, 1, 99, "", "SCHED_FIFO priority");
    v.value("mapper_priority", mapper_priority, 1, 99, "", "SCHED_FIFO priority");
    v.value("lidar_priority", lidar_priority, 1, 99, "", "SCHED_FIFO priority");
    v.value("can_priority", can_priority, 1, 99, "", "SCHED_FIFO priority");
    v.value("planner_cpu", planner_cpu, -1, 1023, "", "CPU the planner thread is pinned to");
    v.value("mapper_cpu", mapper_cpu, -1, 1023, "", "CPU the mapper thread is pinned to");
    v.value("io_cpu", io_cpu, -1, 1023, "", "CPU of the LiDAR and CAN threads");
  }
};

}  // namespace ramp::app
