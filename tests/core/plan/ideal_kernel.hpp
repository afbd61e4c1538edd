// The ideal fused rollout the planner kernel is measured against
// (bench_planner's BM_IdealKernel): the least a rollout of the same problem
// must do. The same state (x, y, heading as a unit vector, yaw, the two wheel
// speeds), the same number of steps, the same noise (Philox knots linear in
// between, NoiseStage), the same motion model and wheel limits (MotionStage)
// and the same stored wheel speeds, plus one map read a step (the blocked
// test) and the squared goal distance summed as the cost. None of the risk
// rules, stop probes or equation (1).
#pragma once

#include <cstdint>

#include "kernel/kernel_config.hpp"
#include "kernel/kernel_math.hpp"
#include "kernel/lane_block.hpp"
#include "kernel/stage_motion.hpp"
#include "kernel/stage_noise.hpp"

namespace ramp::core::bench {

// Lanes k0 .. k0 + L - 1 through the horizon; the same arguments as
// rollout_block's K-sample instance.
template <int L>
void ideal_block(const plan_detail::KernelConfig& cfg, const plan_detail::KernelCycle& cyc, int k0,
                 float* __restrict cost_out, float* __restrict store_left,
                 float* __restrict store_right) noexcept {
  using namespace plan_detail;
  using Noise = NoiseStage<L, true>;
  using Motion = MotionStage<L, true, 0u>;
  LaneBlock<L> b;
  float goal_d2_sum[L];
  std::uint32_t blocked[L];
  for (int i = 0; i < L; ++i) {
    Motion::start_lane(cfg, cyc, b, k0, i);
    Noise::start_lane(cfg, b, k0, i);
    goal_d2_sum[i] = 0.0f;
    blocked[i] = 0u;
  }
  Noise::start(cfg, cyc, b, k0);
  for (int t = 0; t < cfg.steps; ++t) {
    const float mean_l = cyc.mean_left[t];
    const float mean_r = cyc.mean_right[t];
    const float frac = Noise::step(cfg, cyc, b, k0, t);
    float* const out_l = store_left + static_cast<std::ptrdiff_t>(t) * cfg.samples + k0;
    float* const out_r = store_right + static_cast<std::ptrdiff_t>(t) * cfg.samples + k0;
    RAMP_STEP_LOOP
    for (int i = 0; i < L; ++i) {
      const Wheels u =
          Motion::limit(cfg, b, i, Motion::command(b, i, mean_l, mean_r, Noise::at(b, i, frac)));
      out_l[i] = u.left;
      out_r[i] = u.right;
      Motion::move(cfg, b, i, u);
      const std::uint32_t kind = kind_of(cell_at(cyc.map, b.motion.x[i], b.motion.y[i]));
      blocked[i] |= is_kind(kind, CellKind::kBlocked) ? 1u : 0u;
      const float dx = cyc.goal_x - b.motion.x[i];
      const float dy = cyc.goal_y - b.motion.y[i];
      goal_d2_sum[i] += dx * dx + dy * dy;
    }
  }
  for (int i = 0; i < L; ++i) cost_out[i] = blocked[i] != 0u ? kInfCost : goal_d2_sum[i];
}

}  // namespace ramp::core::bench
