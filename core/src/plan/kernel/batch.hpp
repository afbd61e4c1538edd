// A batch of K rollouts: blocks of kLanes samples, each run by the
// rollout_block instance picked once for the batch (the cost, noise and
// storing fixed at compile time, the optional rules of kernel_rules() at run
// time), the blocks spread over the caller's TBB arena.
#pragma once

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/partitioner.h>

#include <cstdint>

#include "kernel_config.hpp"
#include "ramp/core/plan/planner_params.hpp"
#include "ramp/core/plan/trajectory.hpp"
#include "rollout_kernel.hpp"
#include "stage_record.hpp"

namespace ramp::core::plan_detail {

inline constexpr int kLanes = 64;  // samples per rollout block

using Block = void (*)(const KernelConfig&, const KernelCycle&, int, float*, float*, float*,
                       std::uint32_t*, RolloutCost*, const Recorder*) noexcept;

template <int L, bool kNoise, bool kStore, CostKind kCost>
Block pick_rules(unsigned rules) noexcept {
  switch (rules) {
    case 0u:
      return rollout_block<kCost, L, kNoise, kStore, 0u>;
    case 1u:
      return rollout_block<kCost, L, kNoise, kStore, 1u>;
    case 2u:
      return rollout_block<kCost, L, kNoise, kStore, 2u>;
    default:
      return rollout_block<kCost, L, kNoise, kStore, 3u>;
  }
}

template <int L, bool kNoise, bool kStore>
Block pick_block(CostKind cost, unsigned rules) noexcept {
  return cost == CostKind::kRamp ? pick_rules<L, kNoise, kStore, CostKind::kRamp>(rules)
                                 : pick_rules<L, kNoise, kStore, CostKind::kMinTime>(rules);
}

// Calls block_fn(k0) for the first sample k0 of every block of kLanes, one
// block a task (they cost the same, so no partitioner has anything to
// balance); within the caller's arena.
template <typename BlockFn>
void for_each_block(int samples, const BlockFn& block_fn) {
  tbb::parallel_for(
      tbb::blocked_range<int>(0, samples / kLanes, 1),
      [&](const tbb::blocked_range<int>& r) {
        for (int b = r.begin(); b < r.end(); ++b) block_fn(b * kLanes);
      },
      tbb::simple_partitioner());
}

}  // namespace ramp::core::plan_detail
