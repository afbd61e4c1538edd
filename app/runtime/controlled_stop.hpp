// Ramps wheel speeds down to zero at a bounded deceleration: what the robot
// does whenever an input goes stale or no plan is feasible. Real-time safe.
#pragma once

#include <algorithm>
#include <cmath>

namespace ramp::app {

struct WheelSpeeds {
  double left_mps = 0.0;
  double right_mps = 0.0;
};

// One control period of a controlled stop from `current`. Both wheels are
// scaled by one factor, the faster one slowing at decel_mps2: the robot keeps
// the curvature it had and both sides stop together. Ramping each side on its
// own left the faster side turning after the slower one had stopped, a pivot
// at the end of every stop from a curve: on hill30's 30 deg slope that turned
// the robot 10 deg off the ascent before it stood (docs/hil.md "Restart on
// the slope").
[[nodiscard]] inline WheelSpeeds controlled_stop_step(WheelSpeeds current, double decel_mps2,
                                                      double dt_s) noexcept {
  if (!std::isfinite(current.left_mps) || !std::isfinite(current.right_mps)) return {};
  const double fastest = std::max(std::fabs(current.left_mps), std::fabs(current.right_mps));
  if (fastest <= decel_mps2 * dt_s) return {};
  const double scale = (fastest - decel_mps2 * dt_s) / fastest;
  return {current.left_mps * scale, current.right_mps * scale};
}

}  // namespace ramp::app
