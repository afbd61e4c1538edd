#include "app/sim/outcome.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ramp::sim {
namespace {
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kDrivingForward_mps = 0.2;  // below this the robot is not trying to climb
constexpr double kSlipDeadband_mps = 0.1;    // vibration, not slip
}  // namespace

OutcomeDetector::OutcomeDetector(const Scenario& scenario, const World& world)
    : p_(scenario.outcome), goal_(scenario.goal), world_(world) {}

Outcome OutcomeDetector::finish(Outcome o, double t_s) noexcept {
  report_.outcome = o;
  report_.t_s = t_s;
  return o;
}

Outcome OutcomeDetector::update(const VehicleState& s, const ContactSummary& c,
                                double commanded_mps) noexcept {
  if (report_.outcome != Outcome::kRunning) return report_.outcome;
  const Eigen::Matrix3d R = s.rotation.toRotationMatrix();
  const double roll = std::atan2(R(2, 1), R(2, 2)) * kRadToDeg;
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0)) * kRadToDeg;
  report_.max_roll_deg = std::max(report_.max_roll_deg, std::abs(roll));
  report_.max_pitch_deg = std::max(report_.max_pitch_deg, std::abs(pitch));
  for (const auto& o : world_.obstacles) {
    if (o.structure) continue;
    const double d =
        std::hypot(s.position_m.x() - o.center_m.x(), s.position_m.y() - o.center_m.y()) -
        std::max(o.half_m.x(), o.half_m.y());
    report_.min_rock_clearance_m = std::min(report_.min_rock_clearance_m, d);
  }

  if (c.obstacle >= 0) {
    report_.impact_speed_mps = s.velocity_mps.norm();
    report_.hit_structure = world_.obstacles[static_cast<std::size_t>(c.obstacle)].structure;
    return finish(Outcome::kCollision, s.t_s);
  }
  if (c.chassis_ground || std::abs(roll) > p_.tip_roll_deg || std::abs(pitch) > p_.tip_pitch_deg) {
    return finish(Outcome::kTipOver, s.t_s);
  }
  if (std::hypot(s.position_m.x() - goal_.x_m, s.position_m.y() - goal_.y_m) <= goal_.radius_m) {
    return finish(Outcome::kGoal, s.t_s);
  }
  const Eigen::Vector3d body_v = R.transpose() * s.velocity_mps;
  const bool sideways = std::abs(body_v.y()) > p_.slide_lateral_mps;
  const bool backwards = commanded_mps > kDrivingForward_mps && body_v.x() < -p_.slide_lateral_mps;
  // Slow slips add up: a spin turn on a slope drifts downhill at a few
  // decimetres a second, which no speed threshold catches.
  const double dt = s.t_s - last_t_s_;
  last_t_s_ = s.t_s;
  slipped_m_ += dt * std::max(0.0, std::abs(body_v.y()) - kSlipDeadband_mps);
  if (commanded_mps >= 0.0) slipped_m_ += dt * std::max(0.0, -body_v.x() - kSlipDeadband_mps);
  if (slipped_m_ > p_.slide_distance_m) return finish(Outcome::kSlide, s.t_s);
  if (sideways || backwards) {
    if (slide_since_s_ < 0.0) slide_since_s_ = s.t_s;
    if (s.t_s - slide_since_s_ >= p_.slide_time_s) return finish(Outcome::kSlide, s.t_s);
  } else {
    slide_since_s_ = -1.0;
  }
  if (s.t_s >= next_track_s_) {
    track_[static_cast<std::size_t>(track_count_ % kTrack)] = s.position_m.head<2>();
    ++track_count_;
    next_track_s_ += 1.0;
    const int window = std::min(static_cast<int>(std::lround(p_.stuck_window_s)), kTrack - 1);
    if (track_count_ > window) {
      const auto& then = track_[static_cast<std::size_t>((track_count_ - 1 - window) % kTrack)];
      if ((s.position_m.head<2>() - then).norm() < p_.stuck_progress_m) {
        return finish(Outcome::kStuck, s.t_s);
      }
    }
  }
  if (s.t_s >= p_.time_limit_s) return finish(Outcome::kTimeout, s.t_s);
  return Outcome::kRunning;
}

}  // namespace ramp::sim
