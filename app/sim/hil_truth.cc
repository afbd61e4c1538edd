#include "app/sim/hil_truth.hpp"

#include <cmath>

#include "app/dds/ros_convert.hpp"
#include "app/sim/vehicle.hpp"
#include "nav_msgs.h"
#include "ramp/rt/monotonic_clock.hpp"

namespace ramp::sim {
namespace {

constexpr double kPeriod_s = 0.02;
constexpr const char* kTopic = "sim/ground_truth";

app::RecordParams params_of(const std::string& path) {
  app::RecordParams p;
  p.path = path;
  return p;
}

}  // namespace

GroundTruthRecorder::GroundTruthRecorder(const std::string& path, const std::string& odom_frame)
    : recorder_(params_of(path), counters_), frame_(odom_frame) {
  channel_ = recorder_.add_topic(&nav_msgs_msg_dds__Odometry__desc, kTopic);
}

void GroundTruthRecorder::offer(double stamp_s, const VehicleState& st) noexcept {
  if (st.t_s < next_s_) return;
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
