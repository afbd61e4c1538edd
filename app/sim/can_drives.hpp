// The simulated vehicle's two wheel drives as CiA 402 motor controllers on
// the robot's CAN link (the socket transport): hal's FakeCia402Drives (NMT,
// controlword state machine, heartbeat producer and consumer with the 0x6007
// reaction, command timeout, statusword and velocity actual value TPDOs,
// faults), here reporting the physics' measured wheel speeds. The robot's
// binary drives them exactly as it drives the real ones. Single-threaded.
#pragma once

#include <memory>

#include "ramp/hal/can/can_transport.hpp"
#include "ramp/hal/can/fake_motor_controller.hpp"

namespace ramp::sim {

class CanDrives {
 public:
  CanDrives(const hal::CanParams& params, std::unique_ptr<hal::CanTransport> transport);
  // Handles the frames that arrived and sends what is due at now_s, with the
  // measured side rim speeds as velocity actual value.
  void step(double now_s, double left_measured_mps, double right_measured_mps) noexcept;
  // Side speeds the drives regulate to (0 unless Operation Enabled).
  [[nodiscard]] double left_mps() const noexcept { return target_mps(0); }
  [[nodiscard]] double right_mps() const noexcept { return target_mps(1); }
  [[nodiscard]] bool operational() const noexcept;
  hal::FakeCia402Drives& drives() noexcept { return drives_; }
  const hal::FakeCia402Drives& drives() const noexcept { return drives_; }

 private:
  [[nodiscard]] double target_mps(int wheel) const noexcept;
  [[nodiscard]] double sign(int wheel) const noexcept;

  hal::CanParams params_;
  hal::FakeCia402Drives drives_;
};

}  // namespace ramp::sim
