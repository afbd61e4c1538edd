// Objective stage: the rollout's cost. kRamp: equation (1) of the paper in
// the configured reading (docs/planner.md "Readings of equation (1)"): the
// transitions into unknown space, the time to reach and the cost-to-go, the
// speed in unknown space. kMinTime: the fixed-horizon baseline, the time to
// reach plus the cost-to-go from the horizon's end. Each state is observed as
// it is reached; the terms are summed at the horizon's end.
#pragma once

#include <cmath>
#include <cstdint>

#include "kernel_config.hpp"
#include "kernel_math.hpp"
#include "lane_block.hpp"
#include "ramp/core/plan/planner_map.hpp"
#include "ramp/core/plan/planner_params.hpp"

namespace ramp::core::plan_detail {

// Cost-to-go phi from the squared goal distance d2, per the reading.
[[gnu::always_inline]] inline float phi_of(const KernelConfig& cfg, float d2) noexcept {
  const float time_to_go = sqrt_nonneg(d2) * cfg.inv_s;
  const float squared = d2 * cfg.inv_s2;
  return cfg.phi_time_to_go ? time_to_go : squared;
}

// What one unknown state's speed adds to the third term's numerator.
[[gnu::always_inline]] inline float unknown_speed_cost(const KernelConfig& cfg, float v) noexcept {
  const float a = fabsf(v);
  return a * (cfg.speed_linear + cfg.speed_quadratic * a);
}

// The start state as the objective sees it.
struct ObjectiveStart {
  std::int32_t unknown;
  float speed, d2, phi;
};

// The terms of one rollout's cost.
struct CostTerms {
  float first, second, third;
  float ttr_s;  // the time to reach, the horizon when the goal is not reached
};

template <CostKind kCost, int L>
struct ObjectiveStage {
  // State t of lane i is observed: unknown-space transitions, speed, goal.
  [[gnu::always_inline]] static void observe_ramp(const KernelConfig& cfg, CostLanes<L>& c, int i,
                                                  std::int32_t t, float t_s, std::int32_t unknown,
                                                  float speed, float d2, float phi) noexcept {
    const std::int32_t before = 1 - c.reached[i];  // t <= TTR
    const std::int32_t enter = unknown & (1 - c.in_unknown[i]);
    const std::int32_t leave = c.in_unknown[i] & (1 - unknown);
    const float since_exit_s = t_s - c.last_exit_s[i];
    c.transitions[i] += enter;
    c.transition_sum[i] +=
        (enter & before) ? time_price(cfg.stretch_price, since_exit_s) + phi : 0.0f;
    c.unknown_steps[i] += leave ? t - c.enter_step[i] : 0;
    c.enter_step[i] = enter ? t : c.enter_step[i];
    c.last_exit_s[i] = leave ? t_s : c.last_exit_s[i];
    c.unknown_speed_sum[i] += (unknown & before) ? speed : 0.0f;
    c.unknown_ttr[i] += unknown & before;
    c.in_unknown[i] = unknown;
    const std::int32_t via_unknown = cfg.ttr_known_only & (c.transitions[i] > 0 ? 1 : 0);
    const std::int32_t arrive = before & (d2 <= cfg.goal_r2 ? 1 : 0) & (1 - via_unknown);
    c.ttr_s[i] = arrive ? t_s : c.ttr_s[i];
    c.phi_ttr[i] = arrive ? phi : c.phi_ttr[i];
    c.reached[i] |= arrive;
  }

  [[gnu::always_inline]] static ObjectiveStart start(const KernelConfig& cfg,
                                                     const KernelCycle& cyc,
                                                     std::uint32_t start_cell) noexcept {
    const std::int32_t unknown = is_kind(kind_of(start_cell), CellKind::kUnknown) ? 1 : 0;
    const float d2 = cyc.goal_x * cyc.goal_x + cyc.goal_y * cyc.goal_y;
    const float speed = unknown_speed_cost(cfg, 0.5f * (cyc.start.v_left + cyc.start.v_right));
    return {unknown, speed, d2, phi_of(cfg, d2)};
  }

  // The robot comes from known space: starting in unknown is t_1 = 0.
  [[gnu::always_inline]] static void start_lane(const KernelConfig& cfg, LaneBlock<L>& b, int i,
                                                const ObjectiveStart& s) noexcept {
    CostLanes<L>& c = b.cost;
    c.in_unknown[i] = 0;
    c.reached[i] = 0;
    c.enter_step[i] = 0;
    c.transitions[i] = 0;
    c.unknown_steps[i] = 0;
    c.unknown_ttr[i] = 0;
    c.last_exit_s[i] = 0.0f;
    c.transition_sum[i] = 0.0f;
    c.unknown_speed_sum[i] = 0.0f;
    c.ttr_s[i] = 0.0f;
    c.phi_ttr[i] = 0.0f;
    if constexpr (kCost == CostKind::kRamp) {
      observe_ramp(cfg, c, i, 0, 0.0f, s.unknown, s.speed, s.d2, s.phi);
    } else {
      c.reached[i] = s.d2 <= cfg.goal_r2 ? 1 : 0;
    }
  }

  // Lane i reached state state_t (time t_s) at speed v on a cell of `kind`.
  [[gnu::always_inline]] static void observe(const KernelConfig& cfg, const KernelCycle& cyc,
                                             LaneBlock<L>& b, int i, std::int32_t state_t,
                                             float t_s, std::uint32_t kind, float v) noexcept {
    CostLanes<L>& c = b.cost;
    const float dx = cyc.goal_x - b.motion.x[i];
    const float dy = cyc.goal_y - b.motion.y[i];
    const float d2 = dx * dx + dy * dy;
    if constexpr (kCost == CostKind::kRamp) {
      const std::int32_t unknown = is_kind(kind, CellKind::kUnknown) ? 1 : 0;
      observe_ramp(cfg, c, i, state_t, t_s, unknown, unknown_speed_cost(cfg, v), d2,
                   phi_of(cfg, d2));
    } else {
      const std::int32_t arrive = (1 - c.reached[i]) & (d2 <= cfg.goal_r2 ? 1 : 0);
      c.ttr_s[i] = arrive ? t_s : c.ttr_s[i];
      c.reached[i] |= arrive;
    }
  }

  // Lane i's terms at the horizon's end.
  [[gnu::always_inline]] static CostTerms finish(const KernelConfig& cfg, const KernelCycle& cyc,
                                                 const LaneBlock<L>& b, int i) noexcept {
    const CostLanes<L>& c = b.cost;
    const float horizon_s = static_cast<float>(cfg.steps) * cfg.dt_s;
    const float dx = cyc.goal_x - b.motion.x[i];
    const float dy = cyc.goal_y - b.motion.y[i];
    const float phi_end = phi_of(cfg, dx * dx + dy * dy);
    const float ttr = c.reached[i] ? c.ttr_s[i] : horizon_s;
    float first = 0.0f, second = 0.0f, third = 0.0f;
    if constexpr (kCost == CostKind::kRamp) {
      // An unknown stretch still open at T closes at t'_m = T.
      const std::int32_t all_unknown_steps =
          c.unknown_steps[i] + (c.in_unknown[i] ? cfg.steps - c.enter_step[i] : 0);
      // Cut at TTR, the ratio is the mean over exactly the states it sums.
      const std::int32_t unknown_steps = cfg.cut_at_ttr ? c.unknown_ttr[i] : all_unknown_steps;
      const float phi_ttr = c.reached[i] ? c.phi_ttr[i] : phi_end;
      first = c.transitions[i] > 0
                  ? (1.0f - cfg.beta) * c.transition_sum[i] / static_cast<float>(c.transitions[i])
                  : cfg.known_only_first_term * (1.0f - cfg.beta) *
                        (time_price(cfg.stretch_price, ttr) + phi_ttr);
      second = cfg.beta * (time_price(cfg.ttr_price, ttr) + phi_ttr);
      const float steps_f = static_cast<float>(unknown_steps);
      const float denominator =
          cfg.max_unknown_steps > 0.0f ? fminf(steps_f, cfg.max_unknown_steps) : steps_f;
      third = unknown_steps > 0 ? cfg.alpha * c.unknown_speed_sum[i] / denominator : 0.0f;
    } else {
      // Fixed horizon: time to reach plus the cost-to-go from the end of the horizon.
      second = time_price(cfg.ttr_price, ttr) + phi_end;
    }
    return {first, second, third, ttr};
  }
};

}  // namespace ramp::core::plan_detail
