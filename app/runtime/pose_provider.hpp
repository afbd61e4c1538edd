// Where the robot is: base_link in odom over time, and from it (with the
// LiDAR extrinsics) the sensor poses the mapper deskews with.
//
// The odometry input (DDS nav_msgs/Odometry, or the simulator) writes
// samples; the mapper and the control cycle read. This implementation holds
// the newest pose in a latest-value mailbox per reader; a static pose (a
// replay of a parked robot, a bench test) is one sample that never ages.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "ramp/core/types.hpp"
#include "ramp/hal/lidar/lidar_params.hpp"

namespace ramp::app {

inline core::Pose3 extrinsics_pose(const hal::Extrinsics& e) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  core::Pose3 p;
  p.translation_m = {e.x_m, e.y_m, e.z_m};
  p.rotation = Eigen::AngleAxisd(e.yaw_deg * kDeg, Eigen::Vector3d::UnitZ()) *
               Eigen::AngleAxisd(e.pitch_deg * kDeg, Eigen::Vector3d::UnitY()) *
               Eigen::AngleAxisd(e.roll_deg * kDeg, Eigen::Vector3d::UnitX());
  return p;
}

// parent <- child composed with child <- grandchild.
inline core::Pose3 compose(const core::Pose3& a, const core::Pose3& b) noexcept {
  core::Pose3 out;
  out.rotation = a.rotation * b.rotation;
  out.translation_m = a.translation_m + a.rotation * b.translation_m;
  return out;
}

inline core::Pose3 planar_pose(double x_m, double y_m, double yaw_rad) {
  core::Pose3 p;
  p.translation_m = {x_m, y_m, 0.0};
  p.rotation = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ());
  return p;
}

inline double yaw_of(const core::Pose3& p) noexcept {
  const Eigen::Vector3d x = p.rotation * Eigen::Vector3d::UnitX();
  return std::atan2(x.y(), x.x());
}

}  // namespace ramp::app
