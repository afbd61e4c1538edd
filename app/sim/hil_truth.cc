#include "app/sim/hil_truth.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "app/dds/ros_convert.hpp"
#include "app/sim/vehicle.hpp"
#include "app/sim/world.hpp"
#include "nav_msgs.h"
#include "ramp/rt/monotonic_clock.hpp"
#include "sensor_msgs.h"

namespace ramp::sim {
namespace {

constexpr double kPeriod_s = 0.02;
constexpr const char* kTopic = "sim/ground_truth";
constexpr const char* kObstaclesTopic = "sim/obstacles";
// PointCloud2 fields, FLOAT32 = 7.
sensor_msgs_msg_dds__PointField_ kObstacleFields[] = {{const_cast<char*>("x"), 0, 7, 1},
                                                      {const_cast<char*>("y"), 4, 7, 1},
                                                      {const_cast<char*>("z"), 8, 7, 1},
                                                      {const_cast<char*>("radius_m"), 12, 7, 1},
                                                      {const_cast<char*>("structure"), 16, 7, 1}};
constexpr std::uint32_t kObstacleStep = 20;

app::RecordParams params_of(const std::string& path) {
  app::RecordParams p;
  p.path = path;
  return p;
}

}  // namespace

GroundTruthRecorder::GroundTruthRecorder(const std::string& path, const std::string& odom_frame,
                                         const std::vector<Obstacle>& obstacles)
    : recorder_(params_of(path), counters_), frame_(odom_frame) {
  channel_ = recorder_.add_topic(&nav_msgs_msg_dds__Odometry__desc, kTopic);
  obstacles_channel_ =
      recorder_.add_topic(&sensor_msgs_msg_dds__PointCloud2__desc, kObstaclesTopic);
  obstacle_points_.resize(obstacles.size() * kObstacleStep);
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const Obstacle& o = obstacles[i];
    // The radius the trace and the figures use: the footprint's larger half extent.
    const float p[5] = {static_cast<float>(o.center_m.x()), static_cast<float>(o.center_m.y()),
                        static_cast<float>(o.center_m.z()),
                        static_cast<float>(std::max(o.half_m.x(), o.half_m.y())),
                        o.structure ? 1.0f : 0.0f};
    std::memcpy(obstacle_points_.data() + i * kObstacleStep, p, sizeof p);
  }
}

void GroundTruthRecorder::write_obstacles(double stamp_s) noexcept {
  obstacles_written_ = true;
  sensor_msgs_msg_dds__PointCloud2_ c{};
  c.header = {app::dds::to_time(stamp_s), frame_.data()};
  c.height = 1;
  c.width = static_cast<std::uint32_t>(obstacle_points_.size() / kObstacleStep);
  c.fields = {std::size(kObstacleFields), std::size(kObstacleFields), kObstacleFields, false};
  c.point_step = kObstacleStep;
  c.row_step = kObstacleStep * c.width;
  c.data = {static_cast<std::uint32_t>(obstacle_points_.size()),
            static_cast<std::uint32_t>(obstacle_points_.size()), obstacle_points_.data(), false};
  c.is_dense = true;
  recorder_.write_sample(obstacles_channel_, &sensor_msgs_msg_dds__PointCloud2__desc, &c, stamp_s,
                         rt::monotonic_now_ns());
}

void GroundTruthRecorder::offer(double stamp_s, const VehicleState& st) noexcept {
  if (st.t_s < next_s_) return;
  if (!obstacles_written_) write_obstacles(stamp_s);
  next_s_ = st.t_s + kPeriod_s;
  const Eigen::Vector3d fwd = st.rotation * Eigen::Vector3d::UnitX();
  const double yaw_rad = std::atan2(fwd.y(), fwd.x());
  double yaw_rate = 0.0;
  if (last_t_s_ >= 0.0 && st.t_s > last_t_s_) {
    yaw_rate = std::remainder(yaw_rad - last_yaw_rad_, 2.0 * M_PI) / (st.t_s - last_t_s_);
  }
  last_t_s_ = st.t_s;
  last_yaw_rad_ = yaw_rad;
  const Eigen::Vector3d v_body = st.rotation.conjugate() * st.velocity_mps;
  nav_msgs_msg_dds__Odometry_ m{};
  m.header = {app::dds::to_time(stamp_s), frame_.data()};
  m.child_frame_id = const_cast<char*>("base_link_ground_truth");
  m.pose.pose.position = {st.position_m.x(), st.position_m.y(), st.position_m.z()};
  m.pose.pose.orientation = {st.rotation.x(), st.rotation.y(), st.rotation.z(), st.rotation.w()};
  m.twist.twist.linear = {v_body.x(), v_body.y(), v_body.z()};
  m.twist.twist.angular = {0.0, 0.0, yaw_rate};
  recorder_.write_sample(channel_, &nav_msgs_msg_dds__Odometry__desc, &m, stamp_s,
                         rt::monotonic_now_ns());
}

}  // namespace ramp::sim
