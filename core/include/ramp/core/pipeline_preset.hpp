// The pipelines of Table I of the paper as named presets. A pipeline is a
// mapping method and a planner reading together, so the presets sit above
// both core/map and core/plan (library ramp_core), and neither sees the other.
#pragma once

#include "ramp/core/map/map_params.hpp"
#include "ramp/core/plan/planner_params.hpp"

namespace ramp::core {

// Sets map.method and planner.{pipeline, cost, unknown_space, risk_constraints}:
//   p1:   raytracing, min-time MPPI, unknown free
//   p2:   raytracing, min-time MPPI, unknown impenetrable
//   p3:   ground point inflation, min-time MPPI, unknown impenetrable
//   ramp: ground point inflation, equation (1), unknown costed, risk constraints
// Leaves every other field alone. Configuration time; any thread.
void apply_pipeline_preset(Pipeline pipeline, MapParams& map, PlannerParams& planner) noexcept;

// Table I's baselines as the paper runs them, default MPPI: no stop
// constraint (planner.stop_checks) and a centre disc for the footprint (no
// corner circles). The wheel limits, the grip limit and the obstacle test on
// every state stay: they model the platform and what "collision" means to
// every pipeline. RAMP is left alone. Configuration time.
void apply_paper_baseline(PlannerParams& planner) noexcept;

}  // namespace ramp::core
