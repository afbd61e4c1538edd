// ROS 2 message definitions as rosbag2 stores them in a recording (schema
// encoding "ros2msg"): the type's .msg text, then each type it uses, after a
// line of 80 '=' and "MSG: pkg/Name". The .msg text of every type that ramp
// publishes or takes is in one table (ros2msg.cc), one entry per type in the
// fields and order of app/dds/idl; a type's dependencies are found by
// walking that table, never listed by hand.
#pragma once

#include <string>
#include <string_view>

namespace ramp::app::record {

// "nav_msgs::msg::dds_::OccupancyGrid_" (an idlc type name) ->
// "nav_msgs/msg/OccupancyGrid" (the ROS 2 name a recording's schema carries).
[[nodiscard]] std::string ros_type_name(std::string_view dds_type_name);

// The ros2msg schema text of "pkg/msg/Name" with its dependencies appended.
// Throws std::invalid_argument naming a type the table does not hold.
[[nodiscard]] std::string ros2msg_definition(std::string_view ros_type);

}  // namespace ramp::app::record
