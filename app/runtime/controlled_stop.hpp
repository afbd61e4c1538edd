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

// One control period of a controlled stop from `current`.
[[nodiscard]] inline WheelSpeeds controlled_stop_step(WheelSpeeds current, double decel_mps2,
                                                      double dt_s) noexcept {
  const double dv = decel_mps2 * dt_s;
  auto toward_zero = [dv](double v) {
    if (!std::isfinite(v)) return 0.0;
    return v > 0.0 ? std::max(0.0, v - dv) : std::min(0.0, v + dv);
  };
  return {toward_zero(current.left_mps), toward_zero(current.right_mps)};
}

}  // namespace ramp::app
