// The optional rules rollout_block compiles in (kRules), picked once per
// batch: without them their per-step arithmetic is compiled out. kRuleCrest:
// the straight share or the ground under the robot (about 10% of a step);
// kRuleBraking: braking limits other than the acceleration limit (about 20%).
#pragma once

#include "kernel_config.hpp"

namespace ramp::core::plan_detail {

inline constexpr unsigned kRuleCrest = 1u, kRuleBraking = 2u;

inline unsigned kernel_rules(const KernelConfig& cfg, const KernelCycle& cyc) noexcept {
  const bool crest = cfg.straight_lanes_of_64 > 0 || cyc.ground.reach2 >= 0.0f;
  // The braking distances follow from the same limits as the steps.
  const bool braking =
      cfg.max_brake_dv_mps != cfg.max_dv_mps || cfg.downhill_brake_dv_mps != cfg.max_brake_dv_mps;
  return (crest ? kRuleCrest : 0u) | (braking ? kRuleBraking : 0u);
}

}  // namespace ramp::core::plan_detail
