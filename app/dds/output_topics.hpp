// The topics ramp publishes: the one description of its outputs. The
// telemetry thread makes a writer per line; the Foxglove layout's test
// (tests/app/test_foxglove_layout.cc) checks the layout's topics and
// message paths against it. Rates and what fills each message are the
// telemetry thread's (telemetry.hpp).
#pragma once

#include <dds/dds.h>

#include <cstddef>
#include <cstdint>
#include <iterator>
#include <string>

#include "app/config/runtime_params.hpp"
#include "diagnostic_msgs.h"
#include "foxglove_msgs.h"
#include "geometry_msgs.h"
#include "nav_msgs.h"
#include "ramp_msgs.h"
#include "sensor_msgs.h"

namespace ramp::app::dds {

enum class Output : std::uint8_t {
  kMap,
  kTerrain,
  kTerrainGrid,
  kPlan,
  kPlanSteps,
  kCmd,
  kCmdTwist,
  kStatus,
  kDiagnostics,
  kScan,
  kRollouts,
};

struct OutputTopic {
  Output id;
  const char* name;                 // under dds.topic_prefix (null: `setting` names it)
  std::string DdsParams::*setting;  // its whole ROS 2 name in the settings, or null
  const dds_topic_descriptor_t* type;
  bool latched;  // depth 1 (a map or a cloud: the newest is what matters), else dds.qos_depth
};

// In the order of Output.
inline constexpr OutputTopic kOutputTopics[] = {
    {Output::kMap, "map", nullptr, &nav_msgs_msg_dds__OccupancyGrid__desc, true},
    {Output::kTerrain, "terrain", nullptr, &ramp_msgs_msg_dds__TerrainGrid__desc, true},
    {Output::kTerrainGrid, "terrain_grid", nullptr, &foxglove_msgs_msg_dds__Grid__desc, true},
    {Output::kPlan, "plan", nullptr, &nav_msgs_msg_dds__Path__desc, false},
    {Output::kPlanSteps, "plan_steps", nullptr, &ramp_msgs_msg_dds__Plan__desc, false},
    {Output::kCmd, "cmd", nullptr, &ramp_msgs_msg_dds__WheelCommand__desc, false},
    {Output::kCmdTwist, "cmd_twist", nullptr, &geometry_msgs_msg_dds__TwistStamped__desc, false},
    {Output::kStatus, "status", nullptr, &ramp_msgs_msg_dds__Status__desc, false},
    {Output::kDiagnostics, nullptr, &DdsParams::diagnostics_topic,
     &diagnostic_msgs_msg_dds__DiagnosticArray__desc, false},
    {Output::kScan, "scan", nullptr, &sensor_msgs_msg_dds__PointCloud2__desc, true},
    {Output::kRollouts, "rollouts", nullptr, &sensor_msgs_msg_dds__PointCloud2__desc, true},
};
constexpr bool in_output_order() {
  for (std::size_t i = 0; i < std::size(kOutputTopics); ++i) {
    if (static_cast<std::size_t>(kOutputTopics[i].id) != i) return false;
  }
  return true;
}
static_assert(in_output_order(), "kOutputTopics lists the outputs in the order of Output");

[[nodiscard]] const OutputTopic& output_topic(Output id) noexcept;
// Its ROS 2 name under these settings ("ramp/map", "diagnostics").
[[nodiscard]] std::string output_topic_name(const DdsParams& d, const OutputTopic& t);

}  // namespace ramp::app::dds
