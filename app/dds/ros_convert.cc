#include "app/dds/ros_convert.hpp"

#include <bit>
#include <cmath>
#include <cstring>

namespace ramp::app::dds {
namespace {

std::string_view view(const char* s) noexcept { return s == nullptr ? std::string_view{} : s; }

}  // namespace

double to_seconds(const builtin_interfaces_msg_dds__Time_& t) noexcept {
  if (t.nanosec >= 1'000'000'000u) return NAN;  // not a normalised ROS time
  return static_cast<double>(t.sec) + static_cast<double>(t.nanosec) * 1e-9;
}

builtin_interfaces_msg_dds__Time_ to_time(double s) noexcept {
  if (!std::isfinite(s)) return {0, 0};
  const double sec = std::floor(s);
  auto ns = static_cast<std::uint32_t>(std::lround((s - sec) * 1e9));
  auto whole = static_cast<std::int32_t>(sec);
  if (ns >= 1'000'000'000u) {
    ns -= 1'000'000'000u;
    ++whole;
  }
  return {whole, ns};
}

OdomInput decode_odometry(const nav_msgs_msg_dds__Odometry_& m, std::int64_t received_ns) noexcept {
  OdomInput in;
  in.frame_id = view(m.header.frame_id);
  in.child_frame_id = view(m.child_frame_id);
  OdomSample& s = in.sample;
  s.stamp_s = to_seconds(m.header.stamp);
  s.received_ns = received_ns;
  const auto& p = m.pose.pose.position;
  const auto& q = m.pose.pose.orientation;
  s.pose.translation_m = {p.x, p.y, p.z};
  s.pose.rotation = Eigen::Quaterniond(q.w, q.x, q.y, q.z);
  s.vx_mps = m.twist.twist.linear.x;
  s.vy_mps = m.twist.twist.linear.y;
  s.wz_radps = m.twist.twist.angular.z;
  return in;
}

GoalInput decode_goal(const geometry_msgs_msg_dds__PoseStamped_& m) noexcept {
  return {view(m.header.frame_id), m.pose.position.x, m.pose.position.y, m.pose.position.z,
          to_seconds(m.header.stamp)};
}

TfInput decode_transform(const geometry_msgs_msg_dds__TransformStamped_& m) noexcept {
  const auto& t = m.transform.translation;
  const auto& q = m.transform.rotation;
  return {view(m.header.frame_id), view(m.child_frame_id), to_seconds(m.header.stamp),
          core::Pose3{{t.x, t.y, t.z}, Eigen::Quaterniond(q.w, q.x, q.y, q.z)}};
}

std::int8_t occupancy_of(core::CellState s) noexcept {
  switch (s) {
    case core::CellState::kFree:
      return 0;
    case core::CellState::kOccupied:
      return 100;
    case core::CellState::kUnknown:
      break;
  }
  return -1;
}

void encode_map_info(const core::TerrainMap& map, nav_msgs_msg_dds__MapMetaData_& info) noexcept {
  info.map_load_time = {0, 0};
  info.resolution = static_cast<float>(map.resolution_m);
  info.width = static_cast<std::uint32_t>(map.width);
  info.height = static_cast<std::uint32_t>(map.height);
  info.origin.position = {map.origin_x_m, map.origin_y_m, 0.0};
  info.origin.orientation = {0.0, 0.0, 0.0, 1.0};
}

bool encode_occupancy(const core::TerrainMap& map, dds_sequence_int8& data) noexcept {
  const std::size_t n = map.state.size();
  if (n > data._maximum) return false;
  // Same layout on both sides: row-major, row 0 at the lowest y.
  for (std::size_t i = 0; i < n; ++i) data._buffer[i] = occupancy_of(map.state[i]);
  data._length = static_cast<std::uint32_t>(n);
  return true;
}

// FLOAT32 = 7 in foxglove_msgs/PackedElementField; cells are copied as the
// host stores floats, which the Grid's little-endian layout requires.
static_assert(std::endian::native == std::endian::little, "the Grid's cells are little-endian");
foxglove_msgs_msg_dds__PackedElementField_ kTerrainGridFields[2] = {
    {const_cast<char*>("elevation_m"), 0, 7}, {const_cast<char*>("slope_rad"), 4, 7}};

bool encode_terrain_grid(const core::TerrainMap& map, std::span<std::uint8_t> bytes,
                         foxglove_msgs_msg_dds__Grid_& grid) noexcept {
  const std::size_t n = map.elevation_m.size();
  if (n * kTerrainGridCellBytes > bytes.size() || map.slope_rad.size() != n) return false;
  for (std::size_t i = 0; i < n; ++i) {
    const float cell[2] = {map.elevation_m[i], map.slope_rad[i]};
    std::memcpy(bytes.data() + i * kTerrainGridCellBytes, cell, sizeof cell);
  }
  grid.pose.position = {map.origin_x_m, map.origin_y_m, 0.0};
  grid.pose.orientation = {0.0, 0.0, 0.0, 1.0};
  grid.column_count = static_cast<std::uint32_t>(map.width);
  grid.cell_size = {map.resolution_m, map.resolution_m};
  grid.cell_stride = kTerrainGridCellBytes;
  grid.row_stride = kTerrainGridCellBytes * grid.column_count;
  grid.fields._buffer = kTerrainGridFields;
  grid.fields._maximum = grid.fields._length = std::size(kTerrainGridFields);
  grid.fields._release = false;
  grid.data._buffer = bytes.data();
  grid.data._maximum = static_cast<std::uint32_t>(bytes.size());
  grid.data._length = static_cast<std::uint32_t>(n * kTerrainGridCellBytes);
  grid.data._release = false;
  return true;
}

geometry_msgs_msg_dds__Quaternion_ yaw_quaternion(double yaw_rad) noexcept {
  return {0.0, 0.0, std::sin(0.5 * yaw_rad), std::cos(0.5 * yaw_rad)};
}

}  // namespace ramp::app::dds
