// `ramp-sim hil --record`: the vehicle's true pose, as the bench's MCAP
// recording beside the robot's own (ramp --record): nav_msgs/Odometry on
// /sim/ground_truth at 50 Hz, pose in the odom frame (the world the physics
// runs in, where odometry starts), twist in the body frame (linear from the
// physics, yaw rate from successive poses), stamped in the clock the bench
// stamps the published odometry with (the system clock), so the two
// recordings share one timeline. The same writer as ramp's (app/record).
#pragma once

#include <string>

#include "app/record/recorder.hpp"

namespace ramp::sim {

struct VehicleState;

class GroundTruthRecorder {
 public:
  // Configuration time: opens `path` (a failure is counted, see counters()).
  GroundTruthRecorder(const std::string& path, const std::string& odom_frame);
  // Records one sample when the period has passed since the last one.
  void offer(double stamp_s, const VehicleState& st) noexcept;
  void close() noexcept { recorder_.close(); }
  [[nodiscard]] const app::record::RecordCounters& counters() const noexcept { return counters_; }

 private:
  app::record::RecordCounters counters_;
  app::record::Recorder recorder_;
  std::string frame_;
  std::uint16_t channel_ = 0;
  double next_s_ = 0.0, last_t_s_ = -1.0, last_yaw_rad_ = 0.0;
};

}  // namespace ramp::sim
