// The transform tree ramp reads from a ROS 2 system (/tf, /tf_static): how
// much of it is kept, and whether the LiDAR mount comes from it.
#pragma once

#include <string>
#include <vector>

#include "app/config/runtime_params.hpp"

namespace ramp::app {

struct TfParams {
  bool enabled = true;
  std::string topic = "tf";
  std::string static_topic = "tf_static";
  double history_s = 10.0;
  double future_tolerance_s = 0.1;
  int max_frames = 64;
  int edge_samples = 1000;
  bool lidar_mount_from_tf = false;
  std::string lidar_frame_id = "velodyne";
  double mount_wait_s = 2.0;

  template <class V>
  void visit(V& v) {
    v.value("enabled", enabled, false, true, "",
            "take /tf and /tf_static and transform goals from any frame connected to "
            "dds.odom_frame_id (false: goals only in dds.odom_frame_id)");
    v.text("topic", topic, "tf2_msgs/TFMessage input of dynamic transforms");
    v.text("static_topic", static_topic,
           "tf2_msgs/TFMessage input of static transforms (transient local, as tf2 publishes)");
    v.value("history_s", history_s, 0.1, 600.0, "s",
            "dynamic transforms kept per edge; a goal stamped earlier is refused");
    v.value("future_tolerance_s", future_tolerance_s, 0.0, 10.0, "s",
            "a goal stamped this much past an edge's newest transform still uses that transform");
    v.value("max_frames", max_frames, 2, 4096, "frames", "frames the tree holds at most");
    v.value("edge_samples", edge_samples, 2, 1000000, "samples",
            "dynamic samples kept per edge (size for history_s at the fastest /tf rate)");
    v.value("lidar_mount_from_tf", lidar_mount_from_tf, false, true, "",
            "take the LiDAR mount from /tf_static (dds.base_frame_id -> lidar_frame_id) at "
            "start-up instead of lidar.extrinsics (which stays the fallback)");
    v.text("lidar_frame_id", lidar_frame_id, "the LiDAR's frame on /tf_static");
    v.value("mount_wait_s", mount_wait_s, 0.0, 60.0, "s",
            "how long start-up waits for the LiDAR mount on /tf_static");
  }
};

// Problems of a tree that cannot work with the rest of the configuration:
// "key: found 'X', allowed ..." lines.
inline void check_tf(const TfParams& tf, const DdsParams& dds, std::vector<std::string>& problems) {
  // Each sample is a stamp and a pose (64 bytes): at most 256 MB in all.
  constexpr double kMaxSamples = 4.0e6;
  if (static_cast<double>(tf.max_frames) * tf.edge_samples > kMaxSamples) {
    problems.push_back("tf.edge_samples: found '" + std::to_string(tf.edge_samples) +
                       "', allowed: tf.max_frames x tf.edge_samples at most 4000000 (tf.max_frames "
                       "is " +
                       std::to_string(tf.max_frames) + ")");
  }
  if (tf.lidar_mount_from_tf && !(tf.enabled && dds.enabled)) {
    problems.push_back(
        "tf.lidar_mount_from_tf: found 'true', allowed: false while tf.enabled or dds.enabled is "
        "false (the mount comes from /tf_static over DDS)");
  }
  if (tf.lidar_frame_id.empty() || tf.lidar_frame_id == dds.base_frame_id) {
    problems.push_back("tf.lidar_frame_id: found '" + tf.lidar_frame_id +
                       "', allowed: a frame name other than dds.base_frame_id ('" +
                       dds.base_frame_id + "')");
  }
}

}  // namespace ramp::app
