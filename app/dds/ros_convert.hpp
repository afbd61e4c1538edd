// ROS 2 messages (idlc-generated C structs) <-> ramp's plain types. Decoders
// only read the message and never trust it: the checks of input_checks.hpp
// decide. Encoders write into caller-owned, preallocated messages.
#pragma once

#include <cstdint>
#include <span>

#include "app/runtime/control_snapshot.hpp"
#include "app/runtime/input_checks.hpp"
#include "app/runtime/tf_buffer.hpp"
#include "foxglove_msgs.h"
#include "geometry_msgs.h"
#include "nav_msgs.h"
#include "ramp/core/terrain_map.hpp"
#include "ramp_msgs.h"

namespace ramp::app::dds {

// builtin_interfaces/Time <-> seconds. Negative or non-normalised nanosec
// fields give a non-finite or odd time that the checks then reject.
[[nodiscard]] double to_seconds(const builtin_interfaces_msg_dds__Time_& t) noexcept;
[[nodiscard]] builtin_interfaces_msg_dds__Time_ to_time(double s) noexcept;

// nav_msgs/Odometry -> OdomInput (strings view into `m`; a null string is "").
[[nodiscard]] OdomInput decode_odometry(const nav_msgs_msg_dds__Odometry_& m,
                                        std::int64_t received_ns) noexcept;
// geometry_msgs/PoseStamped -> GoalInput (orientation ignored: the planner
// takes a goal position).
[[nodiscard]] GoalInput decode_goal(const geometry_msgs_msg_dds__PoseStamped_& m) noexcept;
// geometry_msgs/TransformStamped (one of a tf2_msgs/TFMessage) -> TfInput
// (strings view into `m`).
[[nodiscard]] TfInput decode_transform(const geometry_msgs_msg_dds__TransformStamped_& m) noexcept;

// The ROS occupancy value of a cell: -1 unknown, 0 free, 100 occupied.
[[nodiscard]] std::int8_t occupancy_of(core::CellState s) noexcept;
// Map geometry into MapMetaData (origin: lower-left corner, identity rotation).
void encode_map_info(const core::TerrainMap& map, nav_msgs_msg_dds__MapMetaData_& info) noexcept;
// Cells into data; false when data's buffer is smaller than the map.
[[nodiscard]] bool encode_occupancy(const core::TerrainMap& map, dds_sequence_int8& data) noexcept;

// foxglove_msgs/Grid of the terrain layers: one element per cell, the
// layers of ramp_msgs/TerrainGrid packed as little-endian float32 (NaN = no
// ground support), in the order of kTerrainGridFields; same cell order and
// origin as the occupancy grid.
inline constexpr std::uint32_t kTerrainGridCellBytes = 8;
// The Grid's fields (name, offset, FLOAT32): what Foxglove colours it by.
extern foxglove_msgs_msg_dds__PackedElementField_ kTerrainGridFields[2];
// Geometry, fields and cells into `grid`, its data in `bytes` (at least
// kTerrainGridCellBytes per cell); false when `bytes` is too small. The
// header (timestamp, frame_id) is the caller's.
[[nodiscard]] bool encode_terrain_grid(const core::TerrainMap& map, std::span<std::uint8_t> bytes,
                                       foxglove_msgs_msg_dds__Grid_& grid) noexcept;

// Yaw about z as a unit quaternion (REP-103: counter-clockwise from x).
[[nodiscard]] geometry_msgs_msg_dds__Quaternion_ yaw_quaternion(double yaw_rad) noexcept;

}  // namespace ramp::app::dds
