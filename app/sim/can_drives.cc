#include "app/sim/can_drives.hpp"

#include <algorithm>
#include <cmath>

namespace ramp::sim {

CanDrives::CanDrives(const hal::CanParams& params, std::unique_ptr<hal::CanTransport> transport,
                     double coast_decel_mps2)
    : params_(params), drives_(params, std::move(transport)), coast_decel_mps2_(coast_decel_mps2) {}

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

// The deceleration of a drive stopping on its own (0: it regulates to its
// target): its ramp's, converted from drive units, or coasting's.
double CanDrives::stop_decel_mps2(int wheel) const noexcept {
  const auto& d = drives_.drive(wheel);
  if (d.stopping) return static_cast<double>(d.stop_decel) / params_.counts_per_mps;
  return d.state == hal::cia402::DriveState::kOperationEnabled ? 0.0 : coast_decel_mps2_;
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
  for (int w = 0; w < 2; ++w) {
    double& v = applied_mps_[w];
    const double dv = stop_decel_mps2(w) * dt_s;
    v = dv > 0.0 ? std::clamp(0.0, v - dv, v + dv) : target_mps(w);
  }
}

}  // namespace ramp::sim
