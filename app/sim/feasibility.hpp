// Is a concrete scenario crossable by its platform at all? A sampled family
// draws some trials no vehicle could drive (a steep hill on slippery ground);
// a planner that refuses them is not failing, so the summary counts them
// apart. The judgement is a friction bound: on ground of slope theta a wheel
// holds only while tan(theta) < mu, and a margin below 1 leaves room for
// braking, turning and load transfer. Configuration time.
#pragma once

#include <string>

#include "app/sim/scenario.hpp"
#include "app/sim/world.hpp"

namespace ramp::sim {

inline constexpr double kDefaultFeasibilityMargin = 0.8;
// The corridor either side of the straight start -> goal line that is judged:
// the robot's half width and room to swerve.
inline constexpr double kFeasibilityCorridorHalfWidth_m = 2.0;

struct Feasibility {
  bool feasible = true;
  double steepest_deg = 0.0;  // steepest ground slope in the corridor
  std::string reason;         // one line, no commas (a trials.csv cell)
};

// Steepest ground slope within half_width_m of the start -> goal line, taken
// from the world's heightfield over a 1 m baseline (a wheelbase: a bump
// smaller than the robot is not a climb). For a profile hill it is
// terrain.slope_deg where the slope is longer than its rounding; the same
// code serves heightmaps and any other terrain that builds a heightfield.
[[nodiscard]] double steepest_route_slope_deg(
    const Scenario& s, const World& w,
    double half_width_m = kFeasibilityCorridorHalfWidth_m) noexcept;

// tan(steepest) < margin * terrain.friction.
[[nodiscard]] Feasibility judge_feasibility(const Scenario& s, const World& w,
                                            double margin = kDefaultFeasibilityMargin);

}  // namespace ramp::sim
