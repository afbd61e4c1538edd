#include "ramp/core/plan/pipeline_preset.hpp"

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

}  // namespace ramp::core
