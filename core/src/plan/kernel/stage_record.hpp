// Recording stage: what a block hands back. The applied wheel speeds of every
// step (kStore: the MPPI update averages them), each sample's cost and
// violated constraints, and for the evaluation of one sequence (L = 1) its
// states (Recorder) and its cost terms (RolloutCost).
#pragma once

#include <cstddef>
#include <cstdint>

#include "kernel_config.hpp"
#include "kernel_math.hpp"
#include "lane_block.hpp"
#include "ramp/core/plan/trajectory.hpp"
#include "stage_objective.hpp"

namespace ramp::core::plan_detail {

// Optional per-state output of an L = 1 run (steps + 1 values each).
struct Recorder {
  float* x = nullptr;
  float* y = nullptr;
  float* yaw = nullptr;
  float* v_left = nullptr;
  float* v_right = nullptr;
};

template <int L, bool kStore>
struct RecordStage {
  // Where step t's applied speeds of lanes k0 .. go: store[t * samples + k].
  [[gnu::always_inline]] static float* controls(const KernelConfig& cfg, float* store, int t,
                                                int k0) noexcept {
    return kStore ? store + static_cast<std::ptrdiff_t>(t) * cfg.samples + k0 : nullptr;
  }

  [[gnu::always_inline]] static void control(float* out_l, float* out_r, int i, Wheels u) noexcept {
    if constexpr (kStore) {
      out_l[i] = u.left;
      out_r[i] = u.right;
    }
  }

  // State state_t of the single lane (L = 1, with a recorder).
  [[gnu::always_inline]] static void state(const Recorder* rec, const LaneBlock<L>& b,
                                           int state_t) noexcept {
    if constexpr (L == 1) {
      if (rec != nullptr) {
        rec->x[state_t] = b.motion.x[0];
        rec->y[state_t] = b.motion.y[0];
        rec->yaw[state_t] = b.motion.yaw[0];
        rec->v_left[state_t] = b.motion.vl[0];
        rec->v_right[state_t] = b.motion.vr[0];
      }
    }
  }

  // Lane i's cost (+inf when it broke a constraint), its violations and, for
  // L = 1, the terms.
  [[gnu::always_inline]] static void result(const LaneBlock<L>& b, int k0, int i,
                                            const CostTerms& terms, float* cost_out,
                                            std::uint32_t* violations_out,
                                            RolloutCost* detail) noexcept {
    const std::uint32_t violations = b.hazard.violations[i];
    const float total = terms.first + terms.second + terms.third;
    cost_out[i] = violations == 0u ? total : kInfCost;
    if constexpr (kStore) violations_out[k0 + i] = violations;
    if constexpr (L == 1) {
      if (detail != nullptr) {
        detail->total = cost_out[i];
        detail->transition_term = terms.first;
        detail->time_to_reach_term = terms.second;
        detail->unknown_speed_term = terms.third;
        detail->transitions = b.cost.transitions[i];
        detail->time_to_reach_s = terms.ttr_s;
        detail->reaches_goal = b.cost.reached[i] != 0;
        detail->violations = violations;
      }
    }
  }
};

}  // namespace ramp::core::plan_detail
