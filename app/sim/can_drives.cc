#include "app/sim/can_drives.hpp"

#include <algorithm>
#include <cmath>

namespace ramp::sim {

CanDrives::CanDrives(const hal::CanParams& params, std::unique_ptr<hal::CanTransport> transport,
                     double quick_stop_decel_mps2)
    : params_(params),
      drives_(params, std::move(transport)),
      quick_stop_decel_mps2_(quick_stop_decel_mps2) {}

double CanDrives::sign(int wheel) const noexcept {
  return (wheel == 0 ? params_.invert_left : params_.invert_right) ? -1.0 : 1.0;
}

double CanDrives::target_mps(int wheel) const noexcept {
  return sign(wheel) * static_cast<double>(drives_.drive(wheel).target_velocity) /
         params_.counts_per_mps;
}

bool CanDrives::operational() const noexcept {
  for (int w = 0; w < 2; ++w) {
    if (drives_.drive(w).state != hal::cia402::DriveState::kOperationEnabled) return false;
  }
  return true;
}

bool CanDrives::stopping_on_its_own(int wheel, double now_s) const noexcept {
  const auto& d = drives_.drive(wheel);
  if (d.state != hal::cia402::DriveState::kOperationEnabled) return true;
  return d.last_command_s >= 0.0 && now_s - d.last_command_s > params_.command_timeout_s;
}

void CanDrives::step(double link_s, double dt_s, double left_measured_mps,
                     double right_measured_mps) noexcept {
  const double fb_counts = params_.feedback_counts_per_mps > 0 ? params_.feedback_counts_per_mps
                                                               : params_.counts_per_mps;
  const double measured[2] = {left_measured_mps, right_measured_mps};
  for (int w = 0; w < 2; ++w) {
    drives_.set_velocity_actual(
        w, static_cast<std::int32_t>(std::lround(sign(w) * measured[w] * fb_counts)));
  }
  drives_.step(link_s);
  const double dv = quick_stop_decel_mps2_ * dt_s;
  for (int w = 0; w < 2; ++w) {
    double& v = applied_mps_[w];
    v = stopping_on_its_own(w, link_s) ? std::clamp(0.0, v - dv, v + dv) : target_mps(w);
  }
}

}  // namespace ramp::sim
