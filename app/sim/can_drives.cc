#include "app/sim/can_drives.hpp"

#include <cmath>

namespace ramp::sim {

CanDrives::CanDrives(const hal::CanParams& params, std::unique_ptr<hal::CanTransport> transport)
    : params_(params), drives_(params, std::move(transport)) {}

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

void CanDrives::step(double now_s, double left_measured_mps, double right_measured_mps) noexcept {
  const double fb_counts = params_.feedback_counts_per_mps > 0 ? params_.feedback_counts_per_mps
                                                               : params_.counts_per_mps;
  const double measured[2] = {left_measured_mps, right_measured_mps};
  for (int w = 0; w < 2; ++w) {
    drives_.set_velocity_actual(
        w, static_cast<std::int32_t>(std::lround(sign(w) * measured[w] * fb_counts)));
  }
  drives_.step(now_s);
}

}  // namespace ramp::sim
