// The planner benchmarks' terrain: a 100 m map at 0.2 m with known, unknown,
// sloped and occupied ground, and the start and goal they plan between.
#pragma once

#include <cmath>

#include "plan_test_maps.hpp"
#include "ramp/core/plan/planner.hpp"

namespace ramp::core::bench {

inline TerrainMap bench_map() {
  TerrainMap m = test::flat_map(500, 500, 0.2, CellState::kFree);
  test::paint(
      m, [](double x, double) { return x > 70.0; }, CellState::kUnknown);
  test::paint(
      m, [](double x, double y) { return std::hypot(x - 80.0, y - 60.0) < 3.0; },
      CellState::kOccupied);
  test::paint_slope(
      m, [](double x, double) { return x > 55.0 && x < 75.0; }, 20.0 * test::kDeg, 0.1);
  return m;
}

inline constexpr VehicleState kBenchStart{50.0, 50.0, 0.2, 3.0, 3.0};
inline constexpr GoalPoint kBenchGoal{90.0, 60.0};

}  // namespace ramp::core::bench
