// Core value types that cross the hal -> core boundary.
// REP-103 frames: x forward, y left, z up. Times are seconds supplied by the
// caller (core reads no clock).
#pragma once

#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>

namespace ramp::core {

// One LiDAR return in the sensor frame, as the hal decoders produce it.
struct LidarPoint {
  float x_m = 0.0f;
  float y_m = 0.0f;
  float z_m = 0.0f;
  float intensity = 0.0f;
  float time_s = 0.0f;  // since the start of the scan the point belongs to
  std::uint16_t ring = 0;
  std::uint8_t return_index = 0;  // 0 strongest/first, 1 last/second
  std::uint8_t reserved = 0;
};
static_assert(sizeof(LidarPoint) == 24);

// A contiguous run of points of one scan (a whole turn or a slice of it).
// Non-owning: the producer keeps the storage alive while the consumer reads.
struct ScanSlice {
  const LidarPoint* points = nullptr;
  std::size_t count = 0;
  double scan_start_s = 0.0;  // absolute time of time_s == 0
};

// Rigid transform child -> parent (e.g. base_link in odom).
struct Pose3 {
  Eigen::Vector3d translation_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
};

struct StampedPose {
  double stamp_s = 0.0;
  Pose3 pose;
};

}  // namespace ramp::core
