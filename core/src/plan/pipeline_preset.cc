#include "ramp/core/plan/pipeline_preset.hpp"

#include <algorithm>

namespace ramp::core {

void apply_pipeline_preset(Pipeline pipeline, MapParams& map, PlannerParams& planner) noexcept {
  planner.pipeline = pipeline;
  switch (pipeline) {
    case Pipeline::kP1:
      map.method = MapMethod::kRaytrace;
      planner.cost = CostKind::kMinTime;
      planner.unknown_space = UnknownSpace::kFree;
      planner.risk_constraints = false;
      break;
    case Pipeline::kP2:
      map.method = MapMethod::kRaytrace;
      planner.cost = CostKind::kMinTime;
      planner.unknown_space = UnknownSpace::kImpenetrable;
      planner.risk_constraints = false;
      break;
    case Pipeline::kP3:
      map.method = MapMethod::kInflation;
      planner.cost = CostKind::kMinTime;
      planner.unknown_space = UnknownSpace::kImpenetrable;
      planner.risk_constraints = false;
      break;
    case Pipeline::kRamp:
      map.method = MapMethod::kInflation;
      planner.cost = CostKind::kRamp;
      planner.unknown_space = UnknownSpace::kCosted;
      planner.risk_constraints = true;
      break;
  }
}

void apply_paper_baseline(PlannerParams& planner) noexcept {
  if (planner.pipeline == Pipeline::kRamp) return;
  planner.stop_checks = false;
  // The disc grows to what the corner circles reached across and along, so
  // the baseline's footprint still covers the body (Settings' footprint rule).
  if (planner.footprint_corner_radius_m > 0.0) {
    planner.footprint_radius_m =
        std::max({planner.footprint_radius_m,
                  planner.footprint_corner_y_m + planner.footprint_corner_radius_m,
                  planner.footprint_corner_x_m + planner.footprint_corner_radius_m});
  }
  planner.footprint_corner_radius_m = 0.0;
}

}  // namespace ramp::core
