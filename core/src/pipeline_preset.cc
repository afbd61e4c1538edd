#include "ramp/core/pipeline_preset.hpp"

#include <algorithm>

namespace ramp::core {

namespace {

// Table I of the paper, one row a pipeline.
struct PresetRow {
  Pipeline pipeline;
  MapMethod method;
  CostKind cost;
  UnknownSpace unknown_space;
  bool risk_constraints;
};
constexpr PresetRow kPresets[] = {
    {Pipeline::kP1, MapMethod::kRaytrace, CostKind::kMinTime, UnknownSpace::kFree, false},
    {Pipeline::kP2, MapMethod::kRaytrace, CostKind::kMinTime, UnknownSpace::kImpenetrable, false},
    {Pipeline::kP3, MapMethod::kInflation, CostKind::kMinTime, UnknownSpace::kImpenetrable, false},
    {Pipeline::kRamp, MapMethod::kInflation, CostKind::kRamp, UnknownSpace::kCosted, true},
};

}  // namespace

void apply_pipeline_preset(Pipeline pipeline, MapParams& map, PlannerParams& planner) noexcept {
  planner.pipeline = pipeline;
  for (const PresetRow& row : kPresets) {
    if (row.pipeline != pipeline) continue;
    map.method = row.method;
    planner.cost = row.cost;
    planner.unknown_space = row.unknown_space;
    planner.risk_constraints = row.risk_constraints;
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
