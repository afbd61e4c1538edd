// The closed-form terrain kinds, each relief added to the profile hill
// (terrain_profile.hpp): a side slope, a ditch across the route, a saddle.
#pragma once

#include "app/sim/world.hpp"

namespace ramp::sim {

// side_slope: the ground rises along +y at cross_slope_deg, 0 on y = 0.
[[nodiscard]] double side_slope_m(const TerrainParams& t, double y_m) noexcept;

// ditch: a trench across the route (along y), centred on ditch_x_m: a flat
// bottom ditch_width_m wide, ditch_depth_m down, walls at ditch_wall_deg,
// the rims and the bottom's corners rounded over edge_round_m. <= 0.
[[nodiscard]] double ditch_m(const TerrainParams& t, double x_m);

// saddle: the hill is a ridge across the route (up the profile's slope, a
// top plateau_m long, down at the same slope) whose top dips to
// hill_height_m - saddle_drop_m over |y| <= saddle_gap_m / 2, the pass's
// flanks at slope_deg too: two hills of hill_height_m either side of the
// route, the route's highest point the saddle point. Replaces the profile.
[[nodiscard]] double saddle_m(const TerrainParams& t, double x_m, double y_m);

}  // namespace ramp::sim
