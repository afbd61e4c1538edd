// What `ramp top` draws, from the latest status, map and plan it received:
// plain text with no terminal control codes (the caller clears the screen),
// so tests can compare it. Pure formatting; the DDS side is cmd_top.cc.
#pragma once

#include <string>
#include <vector>

#include "nav_msgs.h"
#include "ramp_msgs.h"

namespace ramp::app::dds {

struct TopFrame {
  const ramp_msgs_msg_dds__Status_* status = nullptr;  // null: none yet
  const nav_msgs_msg_dds__OccupancyGrid_* map = nullptr;
  const nav_msgs_msg_dds__Path_* plan = nullptr;
  int map_cols = 60, map_rows = 24;  // the coarse picture's size in characters
};

// Lines of the view: health and speeds, per-stage timings, non-zero
// counters, then the map around the robot ('#' occupied, '.' free, ' '
// unknown, '*' plan, '@' robot, 'G' goal), north (+y) up.
std::vector<std::string> render_top(const TopFrame& f);

}  // namespace ramp::app::dds
