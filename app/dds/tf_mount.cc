#include "app/dds/tf_mount.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <numbers>
#include <thread>

#include "app/dds/dds_node.hpp"
#include "app/dds/ros_convert.hpp"
#include "app/runtime/tf_buffer.hpp"
#include "tf2_msgs.h"

namespace ramp::app::dds {
namespace {

// Takes what the tf_static reader holds into the tree.
void take_static(dds_entity_t reader, TfBuffer& tree) {
  void* samples[8] = {};
  dds_sample_info_t infos[8];
  const dds_return_t n = dds_take(reader, samples, infos, 8, 8);
  for (dds_return_t i = 0; i < n; ++i) {
    if (!infos[i].valid_data) continue;
    const auto& m = *static_cast<const tf2_msgs_msg_dds__TFMessage_*>(samples[i]);
    for (std::uint32_t k = 0; k < m.transforms._length; ++k) {
      (void)tree.insert(decode_transform(m.transforms._buffer[k]), true);
    }
  }
  if (n > 0) (void)dds_return_loan(reader, samples, n);
}

std::string edge_name(const Settings& s) {
  return s.dds.base_frame_id + " -> " + s.tf.lidar_frame_id;
}

}  // namespace

hal::Extrinsics extrinsics_of(const core::Pose3& p) noexcept {
  constexpr double kDeg = 180.0 / std::numbers::pi;
  const Eigen::Matrix3d r = p.rotation.normalized().toRotationMatrix();
  return {p.translation_m.x(),
          p.translation_m.y(),
          p.translation_m.z(),
          std::atan2(r(2, 1), r(2, 2)) * kDeg,
          std::asin(std::clamp(-r(2, 0), -1.0, 1.0)) * kDeg,
          std::atan2(r(1, 0), r(0, 0)) * kDeg};
}

LidarMount lidar_mount(const Settings& s) {
  if (!s.tf.lidar_mount_from_tf) return {s.lidar.extrinsics, false, "lidar.extrinsics (config)"};
  const Participant p(s.dds.domain_id, cyclone_env_uri(), s.dds.config_uri, s.dds.security,
                      s.dds.require_security);
  const Endpoint reader = make_reader(p, &tf2_msgs_msg_dds__TFMessage__desc, s.tf.static_topic,
                                      {.reliable = true, .transient_local = true, .depth = 100});
  TfParams one_frame_tree = s.tf;
  one_frame_tree.edge_samples = 2;  // static edges only
  TfCounters counters;
  TfBuffer tree(one_frame_tree, counters);
  const auto until =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(s.tf.mount_wait_s);
  core::Pose3 base_from_sensor;
  for (;;) {
    take_static(reader.entity, tree);
    if (tree.lookup(s.dds.base_frame_id, s.tf.lidar_frame_id, 0.0, base_from_sensor) ==
        TfLookupStatus::kOk) {
      return {extrinsics_of(base_from_sensor), true, "/tf_static " + edge_name(s)};
    }
    if (std::chrono::steady_clock::now() >= until) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  char wait[32];
  std::snprintf(wait, sizeof wait, "%g", s.tf.mount_wait_s);
  return {s.lidar.extrinsics, false,
          "lidar.extrinsics (config): no " + edge_name(s) + " on /tf_static within " + wait + " s"};
}

}  // namespace ramp::app::dds
