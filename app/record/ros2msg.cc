#include "app/record/ros2msg.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace ramp::app::record {
namespace {

struct MsgText {
  std::string_view type;  // pkg/Name
  std::string_view text;  // .msg fields, other types fully qualified
};

// One entry per message type, as in app/dds/idl (a sequence is T[], an
// array T[N]). octet is written uint8, not byte: readers disagree on byte's
// sign (ROS 1 parsers read int8), on uint8 none do.
constexpr MsgText kMessages[] = {
    {"builtin_interfaces/Time", "int32 sec\nuint32 nanosec\n"},
    {"std_msgs/Header", "builtin_interfaces/Time stamp\nstring frame_id\n"},
    {"geometry_msgs/Point", "float64 x\nfloat64 y\nfloat64 z\n"},
    {"geometry_msgs/Quaternion", "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n"},
    {"geometry_msgs/Vector3", "float64 x\nfloat64 y\nfloat64 z\n"},
    {"geometry_msgs/Pose", "geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n"},
    {"geometry_msgs/PoseWithCovariance", "geometry_msgs/Pose pose\nfloat64[36] covariance\n"},
    {"geometry_msgs/Twist", "geometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular\n"},
    {"geometry_msgs/TwistWithCovariance", "geometry_msgs/Twist twist\nfloat64[36] covariance\n"},
    {"geometry_msgs/PoseStamped", "std_msgs/Header header\ngeometry_msgs/Pose pose\n"},
    {"geometry_msgs/TwistStamped", "std_msgs/Header header\ngeometry_msgs/Twist twist\n"},
    {"nav_msgs/Odometry",
     "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\n"
     "geometry_msgs/TwistWithCovariance twist\n"},
    {"nav_msgs/MapMetaData",
     "builtin_interfaces/Time map_load_time\nfloat32 resolution\nuint32 width\nuint32 height\n"
     "geometry_msgs/Pose origin\n"},
    {"nav_msgs/OccupancyGrid", "std_msgs/Header header\nnav_msgs/MapMetaData info\nint8[] data\n"},
    {"nav_msgs/Path", "std_msgs/Header header\ngeometry_msgs/PoseStamped[] poses\n"},
    {"sensor_msgs/PointField",
     "uint8 INT8 = 1\nuint8 UINT8 = 2\nuint8 INT16 = 3\nuint8 UINT16 = 4\nuint8 INT32 = 5\n"
     "uint8 UINT32 = 6\nuint8 FLOAT32 = 7\nuint8 FLOAT64 = 8\n"
     "string name\nuint32 offset\nuint8 datatype\nuint32 count\n"},
    {"sensor_msgs/PointCloud2",
     "std_msgs/Header header\nuint32 height\nuint32 width\nsensor_msgs/PointField[] fields\n"
     "bool is_bigendian\nuint32 point_step\nuint32 row_step\nuint8[] data\nbool is_dense\n"},
    {"diagnostic_msgs/KeyValue", "string key\nstring value\n"},
    {"diagnostic_msgs/DiagnosticStatus",
     "uint8 OK=0\nuint8 WARN=1\nuint8 ERROR=2\nuint8 STALE=3\n"
     "uint8 level\nstring name\nstring message\nstring hardware_id\n"
     "diagnostic_msgs/KeyValue[] values\n"},
    {"diagnostic_msgs/DiagnosticArray",
     "std_msgs/Header header\ndiagnostic_msgs/DiagnosticStatus[] status\n"},
    {"foxglove_msgs/Vector2", "float64 x\nfloat64 y\n"},
    {"foxglove_msgs/PackedElementField",
     "uint8 UNKNOWN=0\nuint8 UINT8=1\nuint8 INT8=2\nuint8 UINT16=3\nuint8 INT16=4\n"
     "uint8 UINT32=5\nuint8 INT32=6\nuint8 FLOAT32=7\nuint8 FLOAT64=8\n"
     "string name\nuint32 offset\nuint8 type\n"},
    {"foxglove_msgs/Grid",
     "builtin_interfaces/Time timestamp\nstring frame_id\ngeometry_msgs/Pose pose\n"
     "uint32 column_count\nfoxglove_msgs/Vector2 cell_size\nuint32 row_stride\n"
     "uint32 cell_stride\nfoxglove_msgs/PackedElementField[] fields\nuint8[] data\n"},
    {"ramp_msgs/WheelCommand",
     "std_msgs/Header header\nfloat64 left_mps\nfloat64 right_mps\nbool sent\nuint8 drive_state\n"
     "uint64 cycle\n"},
    {"ramp_msgs/PlanStep",
     "float32 t_s\nfloat64 x_m\nfloat64 y_m\nfloat32 yaw_rad\nfloat32 v_mps\nuint8 cell\n"},
    {"ramp_msgs/Plan",
     "std_msgs/Header header\nuint8 status\nbool reaches_goal\nfloat32 time_to_reach_s\n"
     "int32 feasible_samples\nramp_msgs/PlanStep[] steps\n"},
    {"ramp_msgs/TerrainGrid",
     "std_msgs/Header header\nnav_msgs/MapMetaData info\nfloat32[] elevation_m\n"
     "float32[] slope_rad\n"},
    {"ramp_msgs/StageTiming",
     "string name\nfloat64 last_ms\nfloat64 p50_ms\nfloat64 p99_ms\nfloat64 max_ms\nuint64 "
     "count\n"},
    {"ramp_msgs/Counter", "string name\nstring unit\nuint64 value\n"},
    {"ramp_msgs/Status",
     "std_msgs/Header header\nuint8 health\nuint8 state_code\nstring state\n"
     "string goal_rejection\nbool goal_active\nfloat64 goal_x_m\nfloat64 goal_y_m\n"
     "float64 x_m\nfloat64 y_m\nfloat64 yaw_rad\nfloat64 left_mps\nfloat64 right_mps\n"
     "float64 lidar_stamp_s\nfloat64 odom_stamp_s\nuint64 cycles\nuint64 overruns\n"
     "string pipeline\nramp_msgs/StageTiming[] stages\nramp_msgs/Counter[] counters\n"
     "diagnostic_msgs/KeyValue[] parameters\n"},
};

const MsgText& find_message(std::string_view type) {
  for (const MsgText& m : kMessages) {
    if (m.type == type) return m;
  }
  throw std::invalid_argument("record: no ROS 2 message definition of '" + std::string(type) +
                              "' (app/record/ros2msg.cc)");
}

// The complex types a .msg text uses, in the order they appear.
std::vector<std::string> used_types(std::string_view text) {
  std::vector<std::string> out;
  std::istringstream lines{std::string(text)};
  std::string field_type;
  for (std::string line; std::getline(lines, line);) {
    std::istringstream(line) >> field_type;
    field_type = field_type.substr(0, field_type.find('['));
    if (field_type.find('/') != std::string::npos) out.push_back(field_type);
  }
  return out;
}

// Depth-first, each type once: what rosbag2 appends after the main text.
void append_dependencies(std::string_view text, std::vector<std::string>& seen) {
  for (const std::string& t : used_types(text)) {
    if (std::find(seen.begin(), seen.end(), t) != seen.end()) continue;
    seen.push_back(t);
    append_dependencies(find_message(t).text, seen);
  }
}

}  // namespace

std::string ros_type_name(std::string_view dds) {
  std::string out;
  std::size_t at = 0;
  while (at <= dds.size()) {
    const std::size_t end = std::min(dds.find("::", at), dds.size());
    std::string_view part = dds.substr(at, end - at);
    if (part != "dds_") {
      if (!part.empty() && part.back() == '_') part.remove_suffix(1);
      if (!out.empty()) out += '/';
      out += part;
    }
    at = end + 2;
  }
  return out;
}

std::string ros2msg_definition(std::string_view ros_type) {
  // "pkg/msg/Name" -> the table's "pkg/Name".
  std::string key(ros_type);
  if (const std::size_t m = key.find("/msg/"); m != std::string::npos) key.erase(m, 4);
  const MsgText& main = find_message(key);
  std::vector<std::string> deps;
  append_dependencies(main.text, deps);
  std::string out(main.text);
  for (const std::string& d : deps) {
    out += std::string(80, '=') + "\nMSG: " + d + "\n" + std::string(find_message(d).text);
  }
  return out;
}

}  // namespace ramp::app::record
