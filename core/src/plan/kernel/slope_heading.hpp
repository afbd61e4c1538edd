// The heading rules on slope cells (the hazard stage's risk rules): the
// heading's deviation from the fall line, whether the robot drives down it,
// and the side-speed projection that keeps samples from turning on a slope.
#pragma once

#include <cmath>
#include <cstdint>

#include "kernel_config.hpp"
#include "kernel_math.hpp"
#include "ramp/core/plan/planner_map.hpp"

namespace ramp::core::plan_detail {

// The heading yaw against a heading cell's ascent yaw a: theta = min(|yaw - a|,
// |yaw - pi - a|) folded, the distance of the heading to the nearest multiple
// of pi from a (0 off slope cells; only the risk constraints read it); and
// whether a robot moving forward (v >= 0) or backward drives down that slope,
// its direction of travel nearer the descent than the ascent (false off
// heading cells). One floor serves both: the multiple of pi is odd when the
// heading is nearer the descent.
// `rule`: the heading rules apply to this state: a heading cell and, with
// the climb reading (climb_only), a heading that climbs at least xi_min along
// the way (dev below the cell's climbing deviation), not a traverse.
struct HeadingOnSlope {
  float dev;
  bool descending;
  bool rule;
};
[[gnu::always_inline]] inline HeadingOnSlope heading_on_slope(float yaw, float v,
                                                              std::uint32_t cell,
                                                              std::int32_t climb_only) noexcept {
  const float ascent =
      static_cast<float>(static_cast<std::int32_t>(cell >> kCellYawShift)) * kCellYawUnitRad;
  float dev = yaw - ascent;
  const float k = floorf(dev * (1.0f / kPif) + 0.5f);
  dev -= kPif * k;
  const bool slope = (cell & kCellHeadingBit) != 0u;
  const bool facing_down = (static_cast<std::int32_t>(k) & 1) != 0;
  const float climb_dev =
      static_cast<float>(static_cast<std::int32_t>((cell >> kCellClimbShift) & kCellClimbMax)) *
      kCellClimbUnitRad;
  const float a = slope ? fabsf(dev) : 0.0f;
  // & and ==, not && and ?:, keep the lane loop free of branches.
  return {a, static_cast<bool>(slope & (facing_down == (v >= 0.0f))),
          static_cast<bool>(slope & ((climb_only == 0) | (a < climb_dev)))};
}

// 1 when the commands of a state whose heading rules apply (`rule`:
// heading_on_slope) with heading deviation dev are projected onto the
// side-speed bound (inside the band, the rules on and projection chosen),
// else 0. Outside the band the robot may turn back freely as long as it
// closes on the band (HazardStage::judge).
[[gnu::always_inline]] inline float slope_locked(const KernelConfig& cfg, bool rule,
                                                 float dev) noexcept {
  const bool lock =
      rule && dev <= cfg.heading_limit_rad && cfg.heading_rules != 0 && cfg.project_slope_turn != 0;
  return lock ? 1.0f : 0.0f;
}

// The wheel commands (ul, ur) moved, where lock is 1, to the pair with the
// same mean speed and the sides apart by the mean sequence's own difference
// (mean_diff: the mean's v_r - v_l at this step, scaled as the sample scales
// the mean), clamped to slope_side_diff_mps. The noise keeps perturbing the
// speed but not the turn: clamping each sample's own difference instead left
// most samples (their difference noise ~1.1 m/s against a 0.2 bound) turning
// at the bound one way or the other, and a robot restarting on hill30's slope
// turned 34 deg off the ascent in 4 s. Before the wheel limits: they move each
// side towards its command by a clamp that is monotone and 1-Lipschitz, so
// from sides already within the bound the applied pair stays within it (to
// the braking rule's per-side difference).
[[gnu::always_inline]] inline void project_side_diff(const KernelConfig& cfg, float lock,
                                                     float mean_diff, float& ul,
                                                     float& ur) noexcept {
  const float mid = 0.5f * (ul + ur);
  // A hair inside the bound: mid +- half rounds, and the state check
  // (|ur - ul| > bound) must not fail on the rounding.
  const float half_bound = 0.49995f * cfg.slope_side_diff_mps;
  const float half = clampf(0.5f * mean_diff, -half_bound, half_bound);
  ul += lock * ((mid - half) - ul);
  ur += lock * ((mid + half) - ur);
}

}  // namespace ramp::core::plan_detail
