#include "app/sim/terrain_shapes.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "app/sim/terrain_profile.hpp"

namespace ramp::sim {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

}  // namespace

double side_slope_m(const TerrainParams& t, double y_m) noexcept {
  return std::tan(t.cross_slope_deg * kDegToRad) * y_m;
}

double ditch_m(const TerrainParams& t, double x_m) {
  const double wall = std::tan(t.ditch_wall_deg * kDegToRad);
  const auto linear = [&](double x) {
    const double from_bottom = std::abs(x - t.ditch_x_m) - t.ditch_width_m / 2;
    return std::clamp(from_bottom * wall, 0.0, t.ditch_depth_m) - t.ditch_depth_m;
  };
  return box_filtered(linear, x_m, t.edge_round_m);
}

double saddle_m(const TerrainParams& t, double x_m, double y_m) {
  if (t.hill_height_m <= 0.0 || slope_length_m(t) <= 0.0) return 0.0;
  const double grade = t.hill_height_m / slope_length_m(t);
  // The ridge along x, 0 to 1: up at the profile's foot, down at its plateau's end.
  const auto ridge = [&](double x) {
    return std::clamp((x - t.runup_m) * grade, 0.0, t.hill_height_m) -
           std::clamp((x - plateau_end_x_m(t)) * grade, 0.0, t.hill_height_m);
  };
  // The ridge's top height across y: the pass's floor, its flanks, the hills.
  const double drop = std::min(t.saddle_drop_m, t.hill_height_m);
  const auto top = [&](double y) {
    return t.hill_height_m - drop +
           std::clamp((std::abs(y) - t.saddle_gap_m / 2) * grade, 0.0, drop);
  };
  return box_filtered(ridge, x_m, t.edge_round_m) / t.hill_height_m *
         box_filtered(top, y_m, t.edge_round_m);
}

}  // namespace ramp::sim
