// The simulated vehicle's two wheel drives as CiA 402 motor controllers on
// the robot's CAN link (the socket transport): hal's FakeCia402Drives (NMT,
// controlword state machine, heartbeat producer and consumer with the 0x6007
// reaction, command timeout, statusword and velocity actual value TPDOs,
// faults), here reporting the physics' measured wheel speeds. The robot's
// binary drives them exactly as it drives the real ones. A drive that stops
// on a ramp (a quick stop as 0x605A says, at 0x6085 as ramp commissioned it;
// a Shutdown as 0x605B says; its command timeout) brings the wheel down at
// that ramp's deceleration; a drive without torque (disabled, fault) lets
// it slow at the coasting deceleration; commanded speeds are applied as
// given, as SIL's drives do. Single-threaded.
#pragma once

#include <memory>

#include "ramp/hal/can/can_transport.hpp"
#include "ramp/hal/can/fake_motor_controller.hpp"

namespace ramp::sim {

class CanDrives {
 public:
  // coast_decel_mps2: how a wheel slows with its drive's power stage off.
  CanDrives(const hal::CanParams& params, std::unique_ptr<hal::CanTransport> transport,
            double coast_decel_mps2);
  // Handles the frames that arrived and sends what is due at link_s, with the
  // measured side rim speeds as velocity actual value; a drive stopping on
  // its own slows its wheel by its deceleration over dt_s of physics. The
  // link's clock (timeouts, heartbeats) is the wall clock: when physics
  // catches up after a stall, simulated time runs faster than the robot's
  // frames can arrive.
  void step(double link_s, double dt_s, double left_measured_mps,
            double right_measured_mps) noexcept;
  // Side speeds the drives regulate to now.
  [[nodiscard]] double left_mps() const noexcept { return applied_mps_[0]; }
  [[nodiscard]] double right_mps() const noexcept { return applied_mps_[1]; }
  [[nodiscard]] bool operational() const noexcept;
  hal::FakeCia402Drives& drives() noexcept { return drives_; }
  const hal::FakeCia402Drives& drives() const noexcept { return drives_; }

 private:
  [[nodiscard]] double target_mps(int wheel) const noexcept;
  [[nodiscard]] double stop_decel_mps2(int wheel) const noexcept;
  [[nodiscard]] double sign(int wheel) const noexcept;

  hal::CanParams params_;
  hal::FakeCia402Drives drives_;
  double coast_decel_mps2_;
  double applied_mps_[2] = {0.0, 0.0};
};

}  // namespace ramp::sim
