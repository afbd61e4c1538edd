// Odometry as the robot's state estimator would give it: sampled at
// odometry.rate_hz, with white noise, delivered odometry.latency_s late. The
// odom frame is the world frame; the twist is in base_link. SIL pushes the
// samples into the robot's pose history; HIL publishes them on rt/odom.
// Single-threaded; the pending queue holds latency x rate samples.
#pragma once

#include <cmath>
#include <deque>
#include <numbers>

#include "app/runtime/pose_provider.hpp"
#include "app/sim/scenario.hpp"
#include "app/sim/vehicle.hpp"
#include "app/sim/world.hpp"

namespace ramp::sim {

class OdometrySim {
 public:
  OdometrySim(const OdometryParams& p, std::uint64_t seed) : p_(p), rng_(seed ^ 0x0D0ull) {}

  // Takes a sample when one is due at s.t_s.
  void sample(const VehicleState& s) {
    if (s.t_s + 1e-9 < next_s_) return;
    next_s_ += 1.0 / p_.rate_hz;
    app::OdomSample o;
    o.stamp_s = s.t_s;
    o.pose = {s.position_m, s.rotation};
    const Eigen::Vector3d body_v = s.rotation.conjugate() * s.velocity_mps;
    o.vx_mps = body_v.x();
    o.vy_mps = body_v.y();
    const double yaw = app::yaw_of(o.pose);
    if (have_last_) {
      o.wz_radps = std::remainder(yaw - last_yaw_, 2 * std::numbers::pi) / (s.t_s - last_t_s_);
    }
    have_last_ = true;
    last_yaw_ = yaw;
    last_t_s_ = s.t_s;
    if (p_.position_noise_m > 0.0) {
      o.pose.translation_m.x() += p_.position_noise_m * rng_.normal();
      o.pose.translation_m.y() += p_.position_noise_m * rng_.normal();
    }
    if (p_.yaw_noise_deg > 0.0) {
      o.pose.rotation =
          Eigen::AngleAxisd(p_.yaw_noise_deg * std::numbers::pi / 180.0 * rng_.normal(),
                            Eigen::Vector3d::UnitZ()) *
          o.pose.rotation;
    }
    pending_.push_back(o);
  }

  // Hands every sample whose latency has passed at now_s to f(OdomSample).
  template <class F>
  void deliver(double now_s, F&& f) {
    while (!pending_.empty() && pending_.front().stamp_s + p_.latency_s <= now_s + 1e-9) {
      f(pending_.front());
      pending_.pop_front();
    }
  }

 private:
  OdometryParams p_;
  SplitMix64 rng_;
  double next_s_ = 0.0;
  bool have_last_ = false;
  double last_yaw_ = 0.0, last_t_s_ = 0.0;
  std::deque<app::OdomSample> pending_;
};

}  // namespace ramp::sim
