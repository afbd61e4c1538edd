// The simulator's DDS participant in hardware-in-the-loop: it publishes the
// vehicle's odometry on rt/odom (nav_msgs/Odometry) and the goal on
// rt/goal_pose, as a state estimator and an operator would, and reads the
// robot's rt/ramp/status to report what the robot thought. Runs on the
// simulator's thread; Cyclone's configuration is CYCLONEDDS_URI (loopback).
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "app/config/settings.hpp"
#include "app/dds/dds_entities.hpp"
#include "app/runtime/pose_history.hpp"

namespace ramp::sim {

// The newest rt/ramp/status as the robot published it.
struct RobotStatus {
  std::uint64_t samples = 0;  // received so far
  int health = -1;            // 0 ok, 1 degraded, 2 stopping, 3 stopped
  int state_code = -1;        // DriveState
  std::string state;          // e.g. "stopping: odometry stale"
  bool goal_active = false;
  std::string goal_rejection;  // why the robot refused the last goal ("": none)
  double x_m = 0.0, y_m = 0.0;
  double odom_stamp_s = 0.0, lidar_stamp_s = 0.0;
  double plan_ms_median = 0.0, plan_ms_max = 0.0, map_ms_median = 0.0, map_ms_max = 0.0;
  std::uint64_t odom_accepted = 0, cycles = 0, overruns = 0;
};

// The newest rt/ramp/map (nav_msgs/OccupancyGrid): row-major, row 0 at the
// lowest y; cells as published (-1 unknown, 0 free, 100 occupied).
struct RobotMap {
  std::uint64_t samples = 0;
  double origin_x_m = 0.0, origin_y_m = 0.0, resolution_m = 0.0;
  int cols = 0, rows = 0;
  std::vector<std::int8_t> cells;
};

// The newest rt/ramp/plan (nav_msgs/Path), odom frame.
struct RobotPlan {
  std::uint64_t samples = 0;
  std::vector<std::pair<double, double>> xy_m;
};

// The newest rt/ramp/rollouts (sensor_msgs/PointCloud2, app/dds/telemetry.cc):
// a sample of the planner's rollouts, odom frame, one point a kept state.
struct RobotRollouts {
  std::uint64_t samples = 0;
  struct Point {
    std::uint32_t rollout;
    float x_m, y_m;
    float cost;  // the rollout's total; -1 for an infeasible one
  };
  std::vector<Point> points;
};

class HilDds {
 public:
  // Configuration time: throws app::dds::DdsError.
  HilDds(const app::Settings& robot, const std::string& cyclone_uri,
         bool with_map_and_plan = false);
  // The sample as the estimator publishes it, stamped stamp_s (system clock).
  void publish_odometry(const app::OdomSample& o, double stamp_s) noexcept;
  void publish_goal(double x_m, double y_m, double stamp_s) noexcept;
  // Takes every waiting status; true when one arrived.
  bool take_status(RobotStatus& s);
  // The same for the map and the plan; their readers exist only when asked
  // for (with_map_and_plan), else these return false.
  bool take_map(RobotMap& m);
  bool take_plan(RobotPlan& p);
  bool take_rollouts(RobotRollouts& r);

  [[nodiscard]] std::uint64_t odometry_published() const noexcept { return odom_sent_; }
  [[nodiscard]] std::uint64_t write_failures() const noexcept { return failures_; }

 private:
  app::dds::Participant participant_;
  app::dds::Endpoint odom_, goal_, status_, map_, plan_, rollouts_;
  std::string odom_frame_, base_frame_;
  std::uint64_t odom_sent_ = 0, failures_ = 0;
};

}  // namespace ramp::sim
