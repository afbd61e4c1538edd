// A wheel port whose feedback, phase and reported faults the test sets, and
// which keeps the last command written: the control cycle's tests and its
// fuzzer drive ControlTask through it.
#pragma once

#include "ramp/hal/can/wheel_command.hpp"

namespace ramp::app {

class FakeWheels final : public hal::WheelCommandSink {
 public:
  void activate(double) noexcept override {}
  void deactivate(double) noexcept override {}
  // The lifecycle's read(): what the test says the drives report.
  hal::WheelIo read(double now_s, hal::WheelFeedback& out) noexcept override {
    out = feedback_;
    out.stamp_s = now_s;
    return io();
  }
  hal::WheelIo write(double l, double r, double, hal::WheelStatus& out) noexcept override {
    last_left = l;
    last_right = r;
    ++calls;
    out = {l, r, true};
    return io();
  }
  const hal::WheelCounters& counters() const noexcept override { return counters_; }
  hal::WheelPhase wheel_phase() const noexcept override { return phase_; }
  hal::WheelIo io() const noexcept {
    return phase_ == hal::WheelPhase::kRecovering ? hal::WheelIo::kDeactivate
           : phase_ == hal::WheelPhase::kFault    ? hal::WheelIo::kError
                                                  : hal::WheelIo::kOk;
  }

  hal::WheelPhase phase_ = hal::WheelPhase::kOperational;
  hal::WheelFeedback feedback_;
  double last_left = 0, last_right = 0;
  int calls = 0;
  hal::WheelCounters counters_;
};

}  // namespace ramp::app
