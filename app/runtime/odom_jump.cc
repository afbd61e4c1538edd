#include "app/runtime/odom_jump.hpp"

#include <algorithm>
#include <cmath>

namespace ramp::app {
namespace {

bool finite(const OdomSample& s) noexcept {
  return std::isfinite(s.stamp_s) && s.pose.translation_m.allFinite() && std::isfinite(s.vx_mps) &&
         std::isfinite(s.vy_mps);
}

// Stamps have nanosecond resolution (builtin_interfaces/Time): differences
// below that are the rounding of sums of periods, not time.
constexpr double kStampResolution_s = 1e-9;

double planar_speed(const OdomSample& s) noexcept { return std::hypot(s.vx_mps, s.vy_mps); }

}  // namespace

double odom_jump_allowance_m(double dt_s, double speed_mps, const OdomJumpParams& p) noexcept {
  const double v0 = std::min(std::abs(speed_mps), p.max_speed_mps);
  const double accelerating = v0 * dt_s + 0.5 * p.max_accel_mps2 * dt_s * dt_s;
  return std::min(accelerating, p.max_speed_mps * dt_s) + p.margin_m;
}

PoseStep OdomJumpMonitor::offer(const OdomSample& s, double speed_mps) noexcept {
  if (!finite(s) || !std::isfinite(speed_mps)) return PoseStep::kNonFinite;
  if (!have_ref_) {
    ref_ = s;
    have_ref_ = true;
    return PoseStep::kFirst;
  }
  if (!(s.stamp_s > ref_.stamp_s)) return PoseStep::kNotNewer;
  const double dt_s = s.stamp_s - ref_.stamp_s;
  const double v = std::max({std::abs(speed_mps), planar_speed(ref_), planar_speed(s)});
  // 3D: on a slope the wheels carry the robot along the ground, z included.
  const double moved_m = (s.pose.translation_m - ref_.pose.translation_m).norm();
  const double excess_m = moved_m - odom_jump_allowance_m(dt_s, v, p_);
  ref_ = s;
  if (p_.margin_m > 0.0 && excess_m > 0.0) {
    ++jumps_;
    last_excess_m_ = excess_m;
    holding_ = true;
    consistent_since_s_ = s.stamp_s;  // the new frame's first pose
    return PoseStep::kJump;
  }
  if (holding_ && p_.resume_s > 0.0 &&
      s.stamp_s - consistent_since_s_ >= p_.resume_s - kStampResolution_s) {
    holding_ = false;
    ++releases_;
  }
  return PoseStep::kConsistent;
}

OdomJumpRecovery::Step OdomJumpRecovery::offer(const OdomSample& s, double speed_mps) noexcept {
  Step step;
  step.jumped = monitor_.offer(s, speed_mps) == PoseStep::kJump;
  if (!monitor_.holding() && monitor_.releases() > clears_asked_) {
    // Consistent again: the old map and warm start are in the frame before the jump.
    clears_asked_ = monitor_.releases();
    step.released = true;
  }
  return step;
}

}  // namespace ramp::app
