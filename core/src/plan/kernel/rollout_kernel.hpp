// The fused rollout: one block of L samples driven through the horizon, one
// step at a time, by the kernel's stages over one structure-of-arrays lane
// block (LaneBlock): noise, motion, hazards, stop probes, objective and
// recording. Each stage is a set of small always-inlined members, so the
// step's statements fuse into one lane loop that clang turns into AVX-512 /
// NEON code, the map read into a gather. Nothing is stored per step except
// the applied wheel speeds, which the MPPI update needs.
//
// One template serves the K-sample rollouts (L = 64, with noise) and the
// evaluation of a single sequence (L = 1, no noise), so the returned
// trajectory is costed by exactly the code that ranked the samples.
#pragma once

#include <cstdint>

#include "kernel_config.hpp"
#include "kernel_math.hpp"
#include "kernel_rules.hpp"
#include "lane_block.hpp"
#include "ramp/core/plan/planner_params.hpp"
#include "ramp/core/plan/trajectory.hpp"
#include "stage_hazards.hpp"
#include "stage_motion.hpp"
#include "stage_noise.hpp"
#include "stage_objective.hpp"
#include "stage_record.hpp"
#include "stage_stop_probe.hpp"

namespace ramp::core::plan_detail {

// The stages of one kernel instance, fixed at compile time.
template <CostKind kCost, int L, bool kNoise, bool kStore, unsigned kRules>
struct KernelStages {
  using Noise = NoiseStage<L, kNoise>;
  using Motion = MotionStage<L, kNoise, kRules>;
  using Hazards = HazardStage<L, kRules>;
  using StopProbe = StopProbeStage<L>;
  using Objective = ObjectiveStage<kCost, L>;
  using Record = RecordStage<L, kStore>;
};

// Runs lanes k0 .. k0 + L - 1. kNoise: add noise (lane k = 0 is the mean
// itself, k = 1 a full stop); otherwise follow the mean exactly. kStore:
// write the applied wheel speeds to store_*[t * samples + k] and each
// sample's violated constraints (kViolation* bits) to violations_out[k].
// kRules: the optional rules compiled in (kernel_rules()).
template <CostKind kCost, int L, bool kNoise, bool kStore, unsigned kRules = 0u>
void rollout_block(const KernelConfig& cfg, const KernelCycle& cyc, int k0,
                   float* __restrict cost_out, float* __restrict store_left,
                   float* __restrict store_right, std::uint32_t* __restrict violations_out,
                   RolloutCost* detail, const Recorder* rec) noexcept {
  using S = KernelStages<kCost, L, kNoise, kStore, kRules>;
  LaneBlock<L> b;
  const HazardStart hazard_start = S::Hazards::start(cfg, cyc);
  const ObjectiveStart objective_start = S::Objective::start(cfg, cyc, hazard_start.cell);
  for (int i = 0; i < L; ++i) {
    S::Motion::start_lane(cfg, cyc, b, k0, i);
    S::Noise::start_lane(cfg, b, k0, i);
    S::Hazards::start_lane(cfg, cyc, b, i, hazard_start);
    S::Objective::start_lane(cfg, b, i, objective_start);
  }
  S::Record::state(rec, b, 0);
  S::Noise::start(cfg, cyc, b, k0);

  for (int t = 0; t < cfg.steps; ++t) {
    const float mean_l = cyc.mean_left[t];
    const float mean_r = cyc.mean_right[t];
    const float frac = S::Noise::step(cfg, cyc, b, k0, t);
    const std::int32_t state_t = t + 1;
    const float t_s = static_cast<float>(state_t) * cfg.dt_s;
    float* const out_l = S::Record::controls(cfg, store_left, t, k0);
    float* const out_r = S::Record::controls(cfg, store_right, t, k0);
    // The fused step: commands, wheel limits, motion, the state's hazards, its cost.
    RAMP_STEP_LOOP
    for (int i = 0; i < L; ++i) {
      Wheels u = S::Motion::command(b, i, mean_l, mean_r, S::Noise::at(b, i, frac));
      u = S::Hazards::project(cfg, b, i, b.motion.mean_scale[i] * (mean_r - mean_l), u);
      u = S::Motion::limit(cfg, b, i, u);
      S::Record::control(out_l, out_r, i, u);
      const Twist tw = S::Motion::move(cfg, b, i, u);
      const std::uint32_t kind = S::Hazards::judge(cfg, cyc, b, i, u, tw);
      S::Objective::observe(cfg, cyc, b, i, state_t, t_s, kind, tw.v);
    }
    S::Hazards::corners(cfg, cyc, b);
    if (S::StopProbe::due(cfg, t)) S::StopProbe::probe(cfg, cyc, b);
    S::Record::state(rec, b, state_t);
  }
  // The horizon ends somewhere: the robot must still be able to stop from there.
  if (cfg.stop_checks != 0) S::StopProbe::probe(cfg, cyc, b);

  for (int i = 0; i < L; ++i) {
    S::Record::result(b, k0, i, S::Objective::finish(cfg, cyc, b, i), cost_out, violations_out,
                      detail);
  }
}

}  // namespace ramp::core::plan_detail
