// Parameter schema and the pipeline presets of Table I.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "ramp/core/pipeline_preset.hpp"
#include "ramp/core/plan/planner_params.hpp"

namespace ramp::core {
namespace {

// Collects the visited keys and checks each default lies within its limits.
struct KeyCollector {
  std::set<std::string> keys;
  int out_of_range = 0;
  template <class T>
  void value(const char* name, T& v, T lo, T hi, const char*, const char*) {
    keys.insert(name);
    if constexpr (!std::is_same_v<T, bool>) {
      if (v < lo || v > hi) ++out_of_range;
    }
  }
  template <class E, std::size_t N>
  void choice(const char* name, E&, const ChoiceNames<E, N>&, const char*) {
    keys.insert(name);
  }
};

TEST(PlannerParams, SchemaListsEveryFieldWithinItsLimits) {
  PlannerParams p;
  KeyCollector c;
  p.visit(c);
  EXPECT_EQ(c.out_of_range, 0);
  for (const char* key : {"pipeline",
                          "cost",
                          "reading",
                          "unknown_space",
                          "risk_constraints",
                          "horizon_s",
                          "rate_hz",
                          "samples",
                          "iterations",
                          "threads",
                          "noise_std_mps",
                          "noise_knot_s",
                          "temperature",
                          "smoothing_half_window",
                          "alpha",
                          "beta",
                          "gamma",
                          "s_default_mps",
                          "goal_radius_m",
                          "footprint_radius_m",
                          "footprint_corner_x_m",
                          "footprint_corner_y_m",
                          "footprint_corner_radius_m",
                          "stop_reaction_s",
                          "straight_noise_share",
                          "unknown_stop_m",
                          "stop_checks",
                          "seed"}) {
    EXPECT_EQ(c.keys.count(key), 1u) << key;
  }
  EXPECT_EQ(c.keys.size(), 28u);  // a new field needs its visit() line and this list
}

// The paper's baselines are default MPPI: no stop constraint and a centre
// disc that still covers what the corner circles did; RAMP keeps everything.
TEST(PipelinePreset, PaperBaselinesDropTheStopConstraintAndCorners) {
  MapParams map;
  PlannerParams p;
  p.footprint_radius_m = 0.8;
  p.footprint_corner_x_m = 0.5;
  p.footprint_corner_y_m = 0.55;
  p.footprint_corner_radius_m = 0.4;
  apply_pipeline_preset(Pipeline::kP2, map, p);
  apply_paper_baseline(p);
  EXPECT_FALSE(p.stop_checks);
  EXPECT_EQ(p.footprint_corner_radius_m, 0.0);
  EXPECT_DOUBLE_EQ(p.footprint_radius_m, 0.95);
  PlannerParams r;
  r.footprint_corner_radius_m = 0.4;
  apply_pipeline_preset(Pipeline::kRamp, map, r);
  apply_paper_baseline(r);
  EXPECT_TRUE(r.stop_checks);
  EXPECT_EQ(r.footprint_corner_radius_m, 0.4);
}

TEST(PipelinePreset, TableOne) {
  MapParams map;
  PlannerParams p;
  apply_pipeline_preset(Pipeline::kP1, map, p);
  EXPECT_EQ(map.method, MapMethod::kRaytrace);
  EXPECT_EQ(p.cost, CostKind::kMinTime);
  EXPECT_EQ(p.unknown_space, UnknownSpace::kFree);
  EXPECT_FALSE(p.risk_constraints);
  apply_pipeline_preset(Pipeline::kP2, map, p);
  EXPECT_EQ(map.method, MapMethod::kRaytrace);
  EXPECT_EQ(p.unknown_space, UnknownSpace::kImpenetrable);
  apply_pipeline_preset(Pipeline::kP3, map, p);
  EXPECT_EQ(map.method, MapMethod::kInflation);
  EXPECT_EQ(p.cost, CostKind::kMinTime);
  EXPECT_EQ(p.unknown_space, UnknownSpace::kImpenetrable);
  apply_pipeline_preset(Pipeline::kRamp, map, p);
  EXPECT_EQ(map.method, MapMethod::kInflation);
  EXPECT_EQ(p.pipeline, Pipeline::kRamp);
  EXPECT_EQ(p.cost, CostKind::kRamp);
  EXPECT_EQ(p.unknown_space, UnknownSpace::kCosted);
  EXPECT_TRUE(p.risk_constraints);
}

TEST(PipelinePreset, StructDefaultsAreRamp) {
  MapParams map;
  PlannerParams defaults;
  PlannerParams p;
  apply_pipeline_preset(Pipeline::kRamp, map, p);
  EXPECT_EQ(p.cost, defaults.cost);
  EXPECT_EQ(p.unknown_space, defaults.unknown_space);
  EXPECT_EQ(p.risk_constraints, defaults.risk_constraints);
}

// The reading that behaves as the paper describes is the default, and no
// preset changes it (P1-P3 share its phi).
TEST(PipelinePreset, ShippedReadingIsLinearTtrForEveryPipeline) {
  EXPECT_EQ(PlannerParams{}.reading, CostReading::kLinearTtr);
  EXPECT_EQ(PlannerParams{}.alpha, 60.0);
  for (Pipeline pl : {Pipeline::kP1, Pipeline::kP2, Pipeline::kP3, Pipeline::kRamp}) {
    MapParams map;
    PlannerParams p;
    apply_pipeline_preset(pl, map, p);
    EXPECT_EQ(p.reading, CostReading::kLinearTtr);
  }
}

}  // namespace
}  // namespace ramp::core
