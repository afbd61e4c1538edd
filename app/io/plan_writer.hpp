// Writes a planned trajectory for people and for checks: CSV (one row per
// rollout step) and a PNG of the map with the trajectory coloured by speed
// (blue slow to green fast, like the paper's Fig. 7). Offline tools only.
#pragma once

#include <string>

#include "ramp/core/plan/trajectory.hpp"
#include "ramp/core/terrain_map.hpp"

namespace ramp::app {

// Header: t,x,y,yaw,v,omega,v_left,v_right,cell,slope (SI units, rad; cell is
// free|unknown|occupied, slope "nan" where the map has no support).
// Throws std::runtime_error.
void write_plan_csv(const std::string& path, const core::Trajectory& trajectory);

// Free cells light grey (darker with slope), unknown mid grey, occupied black;
// the start red, the goal region magenta. Speeds are coloured over
// [0, max_speed_mps]. Upscaled so the longer side has at least ~800 pixels.
void write_plan_png(const std::string& path, const core::TerrainMap& map,
                    const core::Trajectory& trajectory, const core::GoalPoint& goal,
                    double goal_radius_m, double max_speed_mps);

}  // namespace ramp::app
