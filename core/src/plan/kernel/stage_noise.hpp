// Noise stage: the sampling noise of each lane, drawn at knots every
// noise_knot_steps and interpolated linearly in between. Smooth perturbations
// explore speeds the acceleration limit would flatten out of white noise, and
// cost a generator call per knot instead of per step. Counter-based (Philox):
// lane k's noise depends only on (k, knot, iteration, seed), never on the
// thread that runs it. Lane 0 is the mean itself and lane 1 a full stop: no
// noise. kNoise false (the evaluation of one sequence): no noise at all.
#pragma once

#include <cstdint>

#include "kernel_config.hpp"
#include "kernel_math.hpp"
#include "lane_block.hpp"
#include "philox.hpp"

namespace ramp::core::plan_detail {

inline constexpr std::uint32_t kNoiseStream = 0x52414D50u;  // "RAMP": fourth counter word

template <int L, bool kNoise>
struct NoiseStage {
  // Draws the noise of knot j for lanes k0 .. k0 + L - 1 into (left, right).
  // The lanes driven straight (`straight`) take one noise for both wheels:
  // where the sides may not differ (a slope) independent noise leaves almost
  // no rollout feasible.
  [[gnu::always_inline]] static void draw_knot(const KernelConfig& cfg, const KernelCycle& cyc,
                                               const LaneBlock<L>& b, int k0, int j, float* left,
                                               float* right) noexcept {
    RAMP_LANE_LOOP
    for (int i = 0; i < L; ++i) {
      std::uint32_t r0 = static_cast<std::uint32_t>(k0 + i), r1 = static_cast<std::uint32_t>(j);
      std::uint32_t r2 = cyc.iteration, r3 = kNoiseStream;
      philox4x32_10(r0, r1, r2, r3, cfg.key0, cfg.key1);
      left[i] = b.noise.sigma[i] * irwin_hall4(r0, r1);
      right[i] = b.motion.straight[i] != 0.0f ? left[i] : b.noise.sigma[i] * irwin_hall4(r2, r3);
    }
  }

  // Lane i's noise scale (after MotionStage::start set `straight`).
  [[gnu::always_inline]] static void start_lane(const KernelConfig& cfg, LaneBlock<L>& b, int k0,
                                                int i) noexcept {
    const int k = k0 + i;
    b.noise.sigma[i] = (kNoise && k > 1) ? cfg.noise_std_mps : 0.0f;
  }

  // The knots either side of step 0.
  [[gnu::always_inline]] static void start(const KernelConfig& cfg, const KernelCycle& cyc,
                                           LaneBlock<L>& b, int k0) noexcept {
    if constexpr (kNoise) {
      draw_knot(cfg, cyc, b, k0, 0, b.noise.left0, b.noise.right0);
      draw_knot(cfg, cyc, b, k0, 1, b.noise.left1, b.noise.right1);
    }
  }

  // Before step t: moves on to the next pair of knots where t starts one, and
  // returns t's place between the two (0 without noise).
  [[gnu::always_inline]] static float step(const KernelConfig& cfg, const KernelCycle& cyc,
                                           LaneBlock<L>& b, int k0, int t) noexcept {
    if constexpr (kNoise) {
      const int knot = cfg.noise_knot_steps;
      const float inv_knot = 1.0f / static_cast<float>(knot);
      const int phase = t % knot;
      if (phase == 0 && t > 0) {
        for (int i = 0; i < L; ++i) {
          b.noise.left0[i] = b.noise.left1[i];
          b.noise.right0[i] = b.noise.right1[i];
        }
        draw_knot(cfg, cyc, b, k0, t / knot + 1, b.noise.left1, b.noise.right1);
      }
      return static_cast<float>(phase) * inv_knot;
    } else {
      return 0.0f;
    }
  }

  // Lane i's noise at `frac` between the knots.
  [[gnu::always_inline]] static Wheels at(const LaneBlock<L>& b, int i, float frac) noexcept {
    if constexpr (kNoise) {
      const NoiseLanes<L>& n = b.noise;
      return {n.left0[i] + frac * (n.left1[i] - n.left0[i]),
              n.right0[i] + frac * (n.right1[i] - n.right0[i])};
    } else {
      return {0.0f, 0.0f};
    }
  }
};

}  // namespace ramp::core::plan_detail
