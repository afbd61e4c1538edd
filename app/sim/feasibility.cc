#include "app/sim/feasibility.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace ramp::sim {
namespace {

constexpr double kBaseline_m = 1.0;  // slope measured over a wheelbase
constexpr double kDegPerRad = 180.0 / std::numbers::pi;

double slope_at_deg(const Heightfield& g, double x_m, double y_m) noexcept {
  const double d = kBaseline_m / 2;
  const double gx = (g.height_m(x_m + d, y_m) - g.height_m(x_m - d, y_m)) / kBaseline_m;
  const double gy = (g.height_m(x_m, y_m + d) - g.height_m(x_m, y_m - d)) / kBaseline_m;
  return std::atan(std::hypot(gx, gy)) * kDegPerRad;
}

}  // namespace

double steepest_route_slope_deg(const Scenario& s, const World& w, double half_width_m) noexcept {
  const Heightfield& g = w.ground;
  const double x0 = s.start.x_m, y0 = s.start.y_m;
  const double dx = s.goal.x_m - x0, dy = s.goal.y_m - y0;
  const double length_m = std::hypot(dx, dy);
  const double step_m = std::max(g.resolution_m, 0.05);
  const double ux = length_m > 0 ? dx / length_m : 1.0, uy = length_m > 0 ? dy / length_m : 0.0;
  double steepest = 0.0;
  for (double a = 0.0; a <= length_m; a += step_m) {
    for (double c = -half_width_m; c <= half_width_m; c += step_m) {
      steepest = std::max(steepest, slope_at_deg(g, x0 + a * ux - c * uy, y0 + a * uy + c * ux));
    }
  }
  return steepest;
}

Feasibility judge_feasibility(const Scenario& s, const World& w, double margin) {
  Feasibility f;
  f.steepest_deg = steepest_route_slope_deg(s, w);
  const double need = std::tan(f.steepest_deg / kDegPerRad);
  const double grip = margin * s.terrain.friction;
  f.feasible = need < grip;
  char b[200];
  std::snprintf(b, sizeof b, "steepest slope %.1f deg (tan %.2f) %s %.2f x friction %.2f = %.2f",
                f.steepest_deg, need, f.feasible ? "<" : ">=", margin, s.terrain.friction, grip);
  f.reason = b;
  return f;
}

}  // namespace ramp::sim
