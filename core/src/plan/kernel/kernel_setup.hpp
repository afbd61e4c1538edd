// Fills the kernel's inputs from the parameters: KernelConfig once, when the
// planner is built, and KernelCycle each planning cycle.
#pragma once

#include "kernel_config.hpp"
#include "ramp/core/plan/planner_map.hpp"
#include "ramp/core/plan/planner_params.hpp"
#include "ramp/core/plan/trajectory.hpp"

namespace ramp::core::plan_detail {

// The planner's sizes as it derives them from the parameters.
struct KernelSizes {
  int steps = 0;
  int samples = 0;
  float dt_s = 0.05f;
  float track_eff_m = 1.0f;
  int noise_knot_steps = 1;
};

// The sizes from the parameters: the horizon in steps, K rounded up to whole
// blocks of `lanes`, the step, the effective track and the noise knot spacing.
KernelSizes kernel_sizes(const PlannerParams& params, const VehicleParams& vehicle,
                         int lanes) noexcept;

// Configuration time (any thread).
KernelConfig make_kernel_config(const PlannerParams& params, const VehicleParams& vehicle,
                                const RiskParams& risk, const KernelSizes& sizes) noexcept;

// Each cycle, after the map is packed: the map view, the ground under the
// robot, the start state, the goal relative to it, and the mean sequence
// (steps values per wheel). The iteration counter starts at 0.
KernelCycle make_kernel_cycle(const PlannerParams& params, const RiskParams& risk,
                              const PlannerMap& map, const VehicleState& st, const GoalPoint& goal,
                              const float* mean_left, const float* mean_right) noexcept;

}  // namespace ramp::core::plan_detail
