// `ramp-sim hil --record`: the vehicle's true pose, as the bench's MCAP
// recording beside the robot's own (ramp --record): nav_msgs/Odometry on
// /sim/ground_truth at 50 Hz, pose in the odom frame (the world the physics
// runs in, where odometry starts), twist in the body frame (linear from the
// physics, yaw rate from successive poses), stamped in the clock the bench
// stamps the published odometry with (the system clock), so the two
// recordings share one timeline; and the world's obstacles once, with the
// first pose, on /sim/obstacles: sensor_msgs/PointCloud2, one point per
// obstacle (float32 x, y, z of its centre, radius_m in the ground plane,
// structure 1 for a tall landmark, 0 for a rock), odom frame. The same writer
// as ramp's (app/record).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "app/record/recorder.hpp"

namespace ramp::sim {

struct VehicleState;
struct Obstacle;

class GroundTruthRecorder {
 public:
  // Configuration time: opens `path` (a failure is counted, see counters()).
  GroundTruthRecorder(const std::string& path, const std::string& odom_frame,
                      const std::vector<Obstacle>& obstacles);
  // Records one sample when the period has passed since the last one.
  void offer(double stamp_s, const VehicleState& st) noexcept;
  void close() noexcept { recorder_.close(); }
  [[nodiscard]] const app::record::RecordCounters& counters() const noexcept { return counters_; }

 private:
  app::record::RecordCounters counters_;
  app::record::Recorder recorder_;
  std::string frame_;
  void write_obstacles(double stamp_s) noexcept;
  std::uint16_t channel_ = 0, obstacles_channel_ = 0;
  std::vector<std::uint8_t> obstacle_points_;  // kObstacleStep bytes each
  bool obstacles_written_ = false;
  double next_s_ = 0.0, last_t_s_ = -1.0, last_yaw_rad_ = 0.0;
};

}  // namespace ramp::sim
