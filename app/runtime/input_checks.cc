#include "app/runtime/input_checks.hpp"

#include <cmath>

namespace ramp::app {

OdomVerdict check_odometry(const OdomInput& in, const OdomRules& rules, double newest_stamp_s,
                           double now_s) noexcept {
  if (in.frame_id != rules.frame_id || in.child_frame_id != rules.child_frame_id) {
    return OdomVerdict::kWrongFrame;
  }
  const OdomSample& s = in.sample;
  if (!std::isfinite(s.stamp_s) || !s.pose.translation_m.allFinite() ||
      !s.pose.rotation.coeffs().allFinite() || !std::isfinite(s.vx_mps) ||
      !std::isfinite(s.vy_mps) || !std::isfinite(s.wz_radps)) {
    return OdomVerdict::kNonFinite;
  }
  // Estimators publish normalised quaternions; 1e-2 allows float round trips.
  if (std::abs(s.pose.rotation.norm() - 1.0) > 1e-2) return OdomVerdict::kBadRotation;
  // Before the order check: a stamp from the future, once taken, would make
  // every real sample after it "not newer" until the clock caught up.
  if (rules.max_future_s > 0.0 && std::isfinite(now_s) && s.stamp_s - now_s > rules.max_future_s) {
    return OdomVerdict::kFuture;
  }
  if (!(s.stamp_s > newest_stamp_s)) return OdomVerdict::kBackwards;
  if (rules.max_age_s > 0.0 && std::isfinite(now_s) && now_s - s.stamp_s > rules.max_age_s) {
    return OdomVerdict::kStale;
  }
  return OdomVerdict::kAccepted;
}

GoalRules goal_rules(const DdsParams& dds, double map_size_m) noexcept {
  return {dds.goals_enabled, dds.odom_frame_id, dds.goal_reach_m(map_size_m)};
}

GoalVerdict check_goal(const GoalInput& in, const GoalRules& rules, double robot_x_m,
                       double robot_y_m) noexcept {
  if (!rules.enabled) return GoalVerdict::kDisabled;
  if (in.frame_id != rules.frame_id) return GoalVerdict::kWrongFrame;
  if (!std::isfinite(in.x_m) || !std::isfinite(in.y_m)) return GoalVerdict::kNonFinite;
  if (std::hypot(in.x_m - robot_x_m, in.y_m - robot_y_m) > rules.max_distance_m) {
    return GoalVerdict::kTooFar;
  }
  return GoalVerdict::kAccepted;
}

}  // namespace ramp::app
