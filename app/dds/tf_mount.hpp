// Start-up, before the stack is built: the LiDAR mount from /tf_static
// (dds.base_frame_id -> tf.lidar_frame_id, as robot_state_publisher
// publishes a URDF's fixed joints) when tf.lidar_mount_from_tf, waiting at
// most tf.mount_wait_s; else, or when none arrives, the config's
// lidar.extrinsics. Configuration time: allocates, may throw DdsError.
#pragma once

#include <string>

#include "app/config/settings.hpp"
#include "ramp/core/types.hpp"

namespace ramp::app::dds {

struct LidarMount {
  hal::Extrinsics extrinsics;
  bool from_tf = false;
  std::string source;  // which was used, and why: for the start-up message and the status
};

[[nodiscard]] LidarMount lidar_mount(const Settings& settings);

// The mount a transform gives (sensor frame in base_link), as the config
// writes it (roll, pitch, yaw about fixed x, y, z; REP-103).
[[nodiscard]] hal::Extrinsics extrinsics_of(const core::Pose3& base_from_sensor) noexcept;

}  // namespace ramp::app::dds
