#include "app/sim/hil_dds.hpp"

#include <algorithm>
#include <cstring>
#include <string_view>

#include "app/dds/ros_convert.hpp"
#include "geometry_msgs.h"
#include "nav_msgs.h"
#include "ramp_msgs.h"
#include "sensor_msgs.h"

namespace ramp::sim {
namespace {

std::string_view view(const char* s) noexcept { return s == nullptr ? std::string_view{} : s; }

void read_status(const ramp_msgs_msg_dds__Status_& m, RobotStatus& s) {
  ++s.samples;
  s.health = m.health;
  s.state_code = m.state_code;
  s.state = std::string(view(m.state));
  s.goal_active = m.goal_active;
  s.goal_rejection = std::string(view(m.goal_rejection));
  s.x_m = m.x_m;
  s.y_m = m.y_m;
  s.odom_stamp_s = m.odom_stamp_s;
  s.lidar_stamp_s = m.lidar_stamp_s;
  s.cycles = m.cycles;
  s.overruns = m.overruns;
  for (std::uint32_t i = 0; i < m.stages._length; ++i) {
    const auto& st = m.stages._buffer[i];
    if (view(st.name) == "plan") {
      s.plan_ms_median = st.p50_ms;
      s.plan_ms_max = st.max_ms;
    } else if (view(st.name) == "map") {
      s.map_ms_median = st.p50_ms;
      s.map_ms_max = st.max_ms;
    }
  }
  for (std::uint32_t i = 0; i < m.counters._length; ++i) {
    if (view(m.counters._buffer[i].name) == "odom.accepted") {
      s.odom_accepted = m.counters._buffer[i].value;
    }
  }
}

void read_map(const nav_msgs_msg_dds__OccupancyGrid_& g, RobotMap& m) {
  ++m.samples;
  m.origin_x_m = g.info.origin.position.x;
  m.origin_y_m = g.info.origin.position.y;
  m.resolution_m = g.info.resolution;
  m.cols = static_cast<int>(g.info.width);
  m.rows = static_cast<int>(g.info.height);
  m.cells.assign(g.data._buffer, g.data._buffer + g.data._length);
}

void read_plan(const nav_msgs_msg_dds__Path_& p, RobotPlan& out) {
  ++out.samples;
  out.xy_m.clear();
  for (std::uint32_t i = 0; i < p.poses._length; ++i) {
    const auto& q = p.poses._buffer[i].pose.position;
    out.xy_m.emplace_back(q.x, q.y);
  }
}

// The fields by name (the layout is the robot's, not assumed here); a cloud
// without them reads as no rollouts.
void read_rollouts(const sensor_msgs_msg_dds__PointCloud2_& c, RobotRollouts& out) {
  ++out.samples;
  out.points.clear();
  std::int64_t off[4] = {-1, -1, -1, -1};  // x, y, cost, rollout_index
  constexpr const char* kNames[4] = {"x", "y", "cost", "rollout_index"};
  for (std::uint32_t i = 0; i < c.fields._length; ++i) {
    for (int k = 0; k < 4; ++k) {
      if (view(c.fields._buffer[i].name) == kNames[k]) off[k] = c.fields._buffer[i].offset;
    }
  }
  for (const std::int64_t o : off) {
    if (o < 0 || o + 4 > static_cast<std::int64_t>(c.point_step)) return;
  }
  const std::size_t n = std::min<std::size_t>(c.width, c.data._length / c.point_step);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* p = c.data._buffer + i * c.point_step;
    RobotRollouts::Point q{};
    std::memcpy(&q.x_m, p + off[0], 4);
    std::memcpy(&q.y_m, p + off[1], 4);
    std::memcpy(&q.cost, p + off[2], 4);
    std::memcpy(&q.rollout, p + off[3], 4);
    out.points.push_back(q);
  }
}

// Takes every waiting sample of `reader` (type T) into `read`; true when one
// arrived.
template <typename T, typename Read>
bool take_all(const app::dds::Endpoint& reader, Read read) {
  if (reader.entity == 0) return false;
  constexpr int kBatch = 8;
  void* samples[kBatch] = {};
  dds_sample_info_t infos[kBatch];
  bool any = false;
  for (;;) {
    const dds_return_t n = dds_take(reader.entity, samples, infos, kBatch, kBatch);
    if (n <= 0) return any;
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      read(*static_cast<const T*>(samples[i]));
      any = true;
    }
    (void)dds_return_loan(reader.entity, samples, n);
    if (n < kBatch) return any;
  }
}

}  // namespace

HilDds::HilDds(const app::Settings& robot, const std::string& cyclone_uri, bool with_map_and_plan)
    : participant_(robot.dds.domain_id, cyclone_uri, robot.dds.config_uri),
      odom_frame_(robot.dds.odom_frame_id),
      base_frame_(robot.dds.base_frame_id) {
  using app::dds::make_reader;
  using app::dds::make_writer;
  const int depth = robot.dds.qos_depth;
  // An estimator's stream: best effort, as sensor QoS publishes it.
  odom_ = make_writer(participant_, &nav_msgs_msg_dds__Odometry__desc, robot.dds.odom_topic,
                      {.reliable = false, .transient_local = false, .depth = depth});
  goal_ = make_writer(participant_, &geometry_msgs_msg_dds__PoseStamped__desc, robot.dds.goal_topic,
                      {.reliable = true, .transient_local = false, .depth = depth});
  status_ = make_reader(participant_, &ramp_msgs_msg_dds__Status__desc,
                        app::dds::join_topic(robot.dds.topic_prefix, "status"),
                        {.reliable = true, .transient_local = false, .depth = depth});
  if (with_map_and_plan) {  // only the newest of each is drawn
    map_ = make_reader(participant_, &nav_msgs_msg_dds__OccupancyGrid__desc,
                       app::dds::join_topic(robot.dds.topic_prefix, "map"),
                       {.reliable = true, .transient_local = true, .depth = 1});
    plan_ = make_reader(participant_, &nav_msgs_msg_dds__Path__desc,
                        app::dds::join_topic(robot.dds.topic_prefix, "plan"),
                        {.reliable = true, .transient_local = true, .depth = 1});
    rollouts_ = make_reader(participant_, &sensor_msgs_msg_dds__PointCloud2__desc,
                            app::dds::join_topic(robot.dds.topic_prefix, "rollouts"),
                            {.reliable = true, .transient_local = true, .depth = 1});
  }
}

void HilDds::publish_odometry(const app::OdomSample& o, double stamp_s) noexcept {
  nav_msgs_msg_dds__Odometry_ m{};
  m.header.stamp = app::dds::to_time(stamp_s);
  m.header.frame_id = odom_frame_.data();
  m.child_frame_id = base_frame_.data();
  const auto& t = o.pose.translation_m;
  const auto& q = o.pose.rotation;
  m.pose.pose.position = {t.x(), t.y(), t.z()};
  m.pose.pose.orientation = {q.x(), q.y(), q.z(), q.w()};
  m.twist.twist.linear = {o.vx_mps, o.vy_mps, 0.0};
  m.twist.twist.angular = {0.0, 0.0, o.wz_radps};
  if (dds_write(odom_.entity, &m) < 0) {
    ++failures_;
  } else {
    ++odom_sent_;
  }
}

void HilDds::publish_goal(double x_m, double y_m, double stamp_s) noexcept {
  geometry_msgs_msg_dds__PoseStamped_ g{};
  g.header.stamp = app::dds::to_time(stamp_s);
  g.header.frame_id = odom_frame_.data();
  g.pose.position = {x_m, y_m, 0.0};
  g.pose.orientation = {0.0, 0.0, 0.0, 1.0};
  if (dds_write(goal_.entity, &g) < 0) ++failures_;
}

bool HilDds::take_status(RobotStatus& s) {
  return take_all<ramp_msgs_msg_dds__Status_>(
      status_, [&](const ramp_msgs_msg_dds__Status_& m) { read_status(m, s); });
}

bool HilDds::take_map(RobotMap& m) {
  return take_all<nav_msgs_msg_dds__OccupancyGrid_>(
      map_, [&](const nav_msgs_msg_dds__OccupancyGrid_& g) { read_map(g, m); });
}

bool HilDds::take_plan(RobotPlan& p) {
  return take_all<nav_msgs_msg_dds__Path_>(
      plan_, [&](const nav_msgs_msg_dds__Path_& m) { read_plan(m, p); });
}

bool HilDds::take_rollouts(RobotRollouts& r) {
  return take_all<sensor_msgs_msg_dds__PointCloud2_>(
      rollouts_, [&](const sensor_msgs_msg_dds__PointCloud2_& c) { read_rollouts(c, r); });
}

}  // namespace ramp::sim
