// The footprint's corner circles against the packed map's distance field
// (PlannerMap bits 3-14): used per state by the hazard stage and along the
// braking path by the stop-probe stage.
#pragma once

#include <cmath>

#include "kernel_config.hpp"
#include "kernel_math.hpp"
#include "ramp/core/plan/planner_map.hpp"

namespace ramp::core::plan_detail {

// Squared distance (cells^2) from the cell under a relative position to the
// nearest blocked cell, capped (PlannerMap bits 3-14).
[[gnu::always_inline]] inline float blocked_d2_at(const MapView& m, float x, float y) noexcept {
  return static_cast<float>((cell_at(m, x, y) >> kCellDistShift) & kCellDistMax);
}

// The corner circles' squared distances (cells^2) to the nearest blocked cell
// for the robot at (x, y) heading (c, s): the front pair's minimum, and with
// all_four the rear pair's and the minimum over all four.
struct CornerD2 {
  float front, rear, all;
};
[[gnu::always_inline]] inline CornerD2 corner_d2(const KernelConfig& cfg, const MapView& m, float x,
                                                 float y, float c, float s,
                                                 bool all_four) noexcept {
  const float fx = cfg.corner_x_m * c, fy = cfg.corner_x_m * s;   // forward
  const float lx = -cfg.corner_y_m * s, ly = cfg.corner_y_m * c;  // left
  const float front =
      fminf(blocked_d2_at(m, x + fx + lx, y + fy + ly), blocked_d2_at(m, x + fx - lx, y + fy - ly));
  float rear = front, all = front;
  if (all_four) {
    rear = fminf(blocked_d2_at(m, x - fx + lx, y - fy + ly),
                 blocked_d2_at(m, x - fx - lx, y - fy - ly));
    all = fminf(front, rear);
  }
  return {front, rear, all};
}

// A corner circle reaching a blocked cell (d2 <= corner_d2_max) breaks the
// constraint unless it is no closer than `before`: a robot whose wheels are
// already within the margin (it stopped there, or the body slid) may back or
// turn away, as long as it does not come closer, instead of every rollout
// being blocked from state 1 and the robot standing there for good.
[[gnu::always_inline]] inline bool corner_closing(const MapView& m, float d2,
                                                  float before) noexcept {
  return d2 <= m.corner_d2_max && d2 < before;
}

}  // namespace ramp::core::plan_detail
