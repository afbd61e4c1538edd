// The constructed maps of the unknown-space behaviour (docs/planner.md,
// "Readings of equation (1)"): shared by test_behaviour and the table tool
// plan_reading_table, so the documented table and the tests plan the same.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "plan_test_maps.hpp"
#include "ramp/core/map/map_params.hpp"
#include "ramp/core/pipeline_preset.hpp"

namespace ramp::core::test {

// 100 m x 40 m at 0.2 m, x from -10 m (outside the map reads as unknown, so
// the robot is kept 11 m from the border behind it); it starts at rest at
// x = 1 m on the centre line y = 20 m, facing +x.
inline constexpr int kScenarioWidth = 500;
inline constexpr int kScenarioHeight = 200;
inline constexpr double kScenarioRes = 0.2;
inline constexpr double kScenarioOriginX = -10.0;
inline constexpr double kLineY = 20.0;
inline constexpr double kEdgeX = 25.0;  // known space ends here on the edge maps

struct Scenario {
  const char* name;
  TerrainMap map;
  VehicleState start;
  GoalPoint goal;
};

enum class ScenarioId {
  kEdge,
  kEdgeUnknownBehind,
  kEdgeGoalFar,
  kCorridor,
  kPatches,
  kGoalInUnknown,
  kGoalInKnown
};
inline constexpr std::array<ScenarioId, 7> kAllScenarios{
    ScenarioId::kEdge,       ScenarioId::kEdgeUnknownBehind, ScenarioId::kEdgeGoalFar,
    ScenarioId::kCorridor,   ScenarioId::kPatches,           ScenarioId::kGoalInUnknown,
    ScenarioId::kGoalInKnown};

inline Scenario make_scenario(ScenarioId id) {
  TerrainMap map = flat_map(kScenarioWidth, kScenarioHeight, kScenarioRes, CellState::kFree);
  map.origin_x_m = kScenarioOriginX;
  const VehicleState start{1.0, kLineY, 0.0, 0.0, 0.0};
  const auto beyond_edge = [](double x, double) { return x >= kEdgeX; };
  switch (id) {
    case ScenarioId::kEdge:  // an edge across the path, the goal 64 m ahead (beyond the horizon)
      paint(map, beyond_edge, CellState::kUnknown);
      return {"edge", map, start, {65.0, kLineY}};
    case ScenarioId::kEdgeUnknownBehind:  // the map: unknown from 0.5 m behind the robot
      paint(
          map, [](double x, double) { return x < 0.5 || x >= kEdgeX; }, CellState::kUnknown);
      return {"edge, unknown behind", map, start, {65.0, kLineY}};
    case ScenarioId::kEdgeGoalFar:  // the same, the goal 200 m ahead (off the map)
      paint(map, beyond_edge, CellState::kUnknown);
      return {"edge, goal 200 m", map, start, {201.0, kLineY}};
    case ScenarioId::kCorridor:  // a 6 m wide known corridor into unknown space
      paint(
          map, [](double x, double y) { return x >= kEdgeX || std::abs(y - kLineY) > 3.0; },
          CellState::kUnknown);
      return {"corridor", map, start, {65.0, kLineY}};
    case ScenarioId::kPatches:  // two 5 m x 30 m unknown patches on the way, known around
      paint(
          map,
          [](double x, double y) {
            const bool on_line = std::abs(y - kLineY) < 15.0;
            return on_line && ((x >= 20.0 && x < 25.0) || (x >= 40.0 && x < 45.0));
          },
          CellState::kUnknown);
      return {"patches", map, start, {65.0, kLineY}};
    case ScenarioId::kGoalInUnknown:  // the goal 6 m inside the unknown space
      paint(map, beyond_edge, CellState::kUnknown);
      return {"goal in unknown", map, start, {kEdgeX + 6.0, kLineY}};
    case ScenarioId::kGoalInKnown:  // the goal in known space, unknown well beyond it
      paint(
          map, [](double x, double) { return x >= 45.0; }, CellState::kUnknown);
      return {"goal in known", map, start, {30.0, kLineY}};
  }
  return {"", map, start, {}};
}

struct SpeedStats {
  float max_mps = 0.0f;
  float mean_known_mps = 0.0f;    // over states in free cells after the first second
  float mean_unknown_mps = 0.0f;  // over states in unknown cells
  int known = 0, unknown = 0, occupied = 0;
  bool reaches_goal = false;
  float time_to_reach_s = 0.0f;
  double final_x_m = 0.0, final_y_m = 0.0;  // of the whole horizon
};

// Over the states up to the time to reach (the rest is after the goal). The
// first second is left out of the known mean: every plan starts from rest.
inline SpeedStats speed_stats(const Trajectory& tr) {
  SpeedStats s;
  double known_sum = 0.0, unknown_sum = 0.0;
  for (std::size_t i = 1; i < tr.points.size(); ++i) {
    const TrajectoryPoint& p = tr.points[i];
    if (tr.reaches_goal && p.t_s > tr.time_to_reach_s) break;
    s.max_mps = std::max(s.max_mps, std::abs(p.v_mps));
    if (p.cell == CellState::kFree && p.t_s > 1.0f) {
      known_sum += std::abs(p.v_mps);
      ++s.known;
    } else if (p.cell == CellState::kUnknown) {
      unknown_sum += std::abs(p.v_mps);
      ++s.unknown;
    } else if (p.cell == CellState::kOccupied) {
      ++s.occupied;
    }
  }
  s.mean_known_mps = s.known ? static_cast<float>(known_sum / s.known) : 0.0f;
  s.mean_unknown_mps = s.unknown ? static_cast<float>(unknown_sum / s.unknown) : 0.0f;
  s.reaches_goal = tr.reaches_goal;
  s.time_to_reach_s = tr.time_to_reach_s;
  s.final_x_m = tr.points.back().x_m;
  s.final_y_m = tr.points.back().y_m;
  return s;
}

// The planner settings of the behaviour tests and the table: a converged
// offline plan (K = 1024, 40 iterations), seed fixed.
inline PlannerParams scenario_params(Pipeline pipeline, CostReading reading, double alpha) {
  PlannerParams p = test_params(1024, 40);
  MapParams map;
  apply_pipeline_preset(pipeline, map, p);
  p.reading = reading;
  p.alpha = alpha;
  return p;
}

inline constexpr bool kCruising = true;

// Cruising: both wheels at the speed limit in the start state (the robot
// mid-run, as in the paper's Fig. 7); otherwise from rest.
inline SpeedStats plan_scenario(const Scenario& sc, const PlannerParams& p, bool cruising,
                                const VehicleParams& vehicle = VehicleParams{}) {
  Planner planner(p, vehicle, RiskParams{});
  VehicleState start = sc.start;
  if (cruising) start.v_left_mps = start.v_right_mps = vehicle.max_wheel_speed_mps;
  planner.plan(sc.map, start, sc.goal);
  return speed_stats(planner.trajectory());
}

}  // namespace ramp::core::test
