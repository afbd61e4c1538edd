// Stop-probe stage: could the robot still brake to a stop from this state?
// The straight braking path, v t_reaction + v^2 / 2b at the state's braking
// limit b, is probed at four points for a blocked or too steep cell, for the
// leading corner circles, and for its end inside the sensor's shadow. Run
// every kStopProbeSteps states (a rock seen late, its near face turning
// occupied cycle after cycle, is then passed slowly enough to stop) and at
// the horizon's end (no plan ends at speed in front of a wall).
#pragma once

#include <cmath>
#include <cstdint>

#include "corner_circles.hpp"
#include "kernel_config.hpp"
#include "kernel_math.hpp"
#include "lane_block.hpp"
#include "ramp/core/plan/planner_map.hpp"
#include "ramp/core/plan/trajectory.hpp"

namespace ramp::core::plan_detail {

// States between two braking-path probes along a rollout (0.2 s at 20 Hz).
inline constexpr int kStopProbeSteps = 4;

// kViolationNoStop when the straight braking path from (x, y) at speed v along
// (c, s), v t_reaction + v^2 / 2b at the state's braking limit b
// (inv_two_decel = 1 / 2b), probed at four points, meets a blocked or too
// steep cell.
[[gnu::always_inline]] inline std::uint32_t stop_violation(const KernelConfig& cfg,
                                                           const MapView& m, float x, float y,
                                                           float c, float s, float v,
                                                           float inv_two_decel) noexcept {
  const float quarter = (v * fabsf(v) * inv_two_decel + v * cfg.stop_reaction_s) * 0.25f;
  std::uint32_t viol = 0u;
  for (int q = 1; q <= 4; ++q) {
    const float d = quarter * static_cast<float>(q);
    const std::uint32_t kind = kind_of(cell_at(m, x + d * c, y + d * s));
    viol |= kind >= static_cast<std::uint32_t>(CellKind::kBlocked) ? kViolationNoStop : 0u;
  }
  return viol;
}

// kViolationNoStop when the braking path from (x, y) at speed v along (c, s)
// ends more than unknown_stop_m inside the sensor's shadow: the point that far
// before its end and the end are both hidden cells (PlannerMap bit 15), so the
// robot could not stop short of what may stand just past a crest. A path
// shorter than unknown_stop_m is never judged: slow enough, the robot may
// drive into the shadow.
[[gnu::always_inline]] inline std::uint32_t unknown_stop_violation(const KernelConfig& cfg,
                                                                   const MapView& m, float x,
                                                                   float y, float c, float s,
                                                                   float v,
                                                                   float inv_two_decel) noexcept {
  const float d = v * fabsf(v) * inv_two_decel + v * cfg.stop_reaction_s;
  const float back = d - (d < 0.0f ? -cfg.unknown_stop_m : cfg.unknown_stop_m);
  const bool far = fabsf(d) > cfg.unknown_stop_m;
  const std::uint32_t end = cell_at(m, x + d * c, y + d * s);
  const std::uint32_t before = cell_at(m, x + back * c, y + back * s);
  return (far && (end & before & kCellHiddenBit) != 0u) ? kViolationNoStop : 0u;
}

// kViolationNoStop when braking from (x, y) at speed v along (c, s), probed at
// the four points of stop_violation, brings a leading corner within the margin
// and closer than it is now (lead_now: the front pair's distance driving
// forward, the rear pair's backing). Backing, the braking path runs behind the
// robot and the rear wheels lead: seen from the reversed heading they are its
// front pair, so the probes take (-c, -s) and |v|.
[[gnu::always_inline]] inline std::uint32_t stop_corner_violation(const KernelConfig& cfg,
                                                                  const MapView& m, float x,
                                                                  float y, float c, float s,
                                                                  float v, float lead_now,
                                                                  float inv_two_decel) noexcept {
  const float sign = v < 0.0f ? -1.0f : 1.0f;
  c *= sign;
  s *= sign;
  v = fabsf(v);
  const float quarter = (v * v * inv_two_decel + v * cfg.stop_reaction_s) * 0.25f;
  // The four probes written out: a loop here kept clang from vectorising the lanes.
  const float d1 = quarter, d2 = 2.0f * quarter, d3 = 3.0f * quarter, d4 = 4.0f * quarter;
  const float mn = fminf(fminf(corner_d2(cfg, m, x + d1 * c, y + d1 * s, c, s, false).front,
                               corner_d2(cfg, m, x + d2 * c, y + d2 * s, c, s, false).front),
                         fminf(corner_d2(cfg, m, x + d3 * c, y + d3 * s, c, s, false).front,
                               corner_d2(cfg, m, x + d4 * c, y + d4 * s, c, s, false).front));
  return corner_closing(m, mn, lead_now) ? kViolationNoStop : 0u;
}

template <int L>
struct StopProbeStage {
  // Whether the state reached by step t is probed along the way.
  [[gnu::always_inline]] static bool due(const KernelConfig& cfg, int t) noexcept {
    return cfg.stop_checks != 0 && t % kStopProbeSteps == kStopProbeSteps - 1;
  }

  // Every lane's braking path from its current state: the map, then (each a
  // lane loop of its own behind a uniform test) the corners and the shadow.
  [[gnu::always_inline]] static void probe(const KernelConfig& cfg, const KernelCycle& cyc,
                                           LaneBlock<L>& b) noexcept {
    const MotionLanes<L>& m = b.motion;
    HazardLanes<L>& h = b.hazard;
    RAMP_STEP_LOOP
    for (int i = 0; i < L; ++i) {
      h.violations[i] |= stop_violation(cfg, cyc.map, m.x[i], m.y[i], m.c[i], m.s[i],
                                        0.5f * (m.vl[i] + m.vr[i]), h.inv_two_decel[i]);
    }
    if (cfg.corners != 0) {
      RAMP_STEP_LOOP
      for (int i = 0; i < L; ++i) {
        h.violations[i] |=
            stop_corner_violation(cfg, cyc.map, m.x[i], m.y[i], m.c[i], m.s[i],
                                  0.5f * (m.vl[i] + m.vr[i]), h.corner_lead[i], h.inv_two_decel[i]);
      }
    }
    if (cfg.unknown_stop_m > 0.0f) {
      RAMP_STEP_LOOP
      for (int i = 0; i < L; ++i) {
        h.violations[i] |= unknown_stop_violation(cfg, cyc.map, m.x[i], m.y[i], m.c[i], m.s[i],
                                                  0.5f * (m.vl[i] + m.vr[i]), h.inv_two_decel[i]);
      }
    }
  }
};

}  // namespace ramp::core::plan_detail
