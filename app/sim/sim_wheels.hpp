// The simulated drives as the control cycle sees them: a WheelCommandSink
// that clamps like the CAN sinks and holds the latest side speeds for the
// physics. Always operational (a HIL mode puts the real CAN protocol here).
#pragma once

#include "ramp/hal/can/wheel_command.hpp"

namespace ramp::sim {

class SimWheels final : public hal::WheelCommandSink {
 public:
  explicit SimWheels(double max_wheel_mps) : max_mps_(max_wheel_mps) {}
  void activate(double /*now_s*/) noexcept override {}
  void deactivate(double /*now_s*/) noexcept override { left_mps_ = right_mps_ = 0.0; }
  // No measured speeds: the planner starts from the last command.
  hal::WheelIo read(double now_s, hal::WheelFeedback& out) noexcept override {
    out = hal::WheelFeedback{};
    out.phase = hal::WheelPhase::kOperational;
    out.stamp_s = now_s;
    return hal::WheelIo::kOk;
  }
  hal::WheelIo write(double left_mps, double right_mps, double /*now_s*/,
                     hal::WheelStatus& out) noexcept override {
    ++counters_.cycles;
    left_mps_ = hal::sanitize_wheel_command(left_mps, max_mps_, counters_);
    right_mps_ = hal::sanitize_wheel_command(right_mps, max_mps_, counters_);
    counters_.commands_sent += 2;
    out = {left_mps_, right_mps_, true};
    return hal::WheelIo::kOk;
  }
  const hal::WheelCounters& counters() const noexcept override { return counters_; }
  hal::WheelPhase wheel_phase() const noexcept override { return hal::WheelPhase::kOperational; }

  [[nodiscard]] double left_mps() const noexcept { return left_mps_; }
  [[nodiscard]] double right_mps() const noexcept { return right_mps_; }

 private:
  double max_mps_;
  double left_mps_ = 0.0, right_mps_ = 0.0;
  hal::WheelCounters counters_;
};

}  // namespace ramp::sim
