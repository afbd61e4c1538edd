// One control cycle against a wheel driver as the control task runs it:
// activate (idempotent), read(), then write(). Shared by the CAN tests.
#pragma once

#include "ramp/hal/can/wheel_command.hpp"

namespace ramp::hal {

struct WheelCycle {
  WheelIo io = WheelIo::kOk;
  WheelPhase phase = WheelPhase::kInactive;
  double left_sent_mps = 0.0, right_sent_mps = 0.0;
  bool sent = false;
  std::uint16_t faults = kWheelFaultNone;  // what read() reported
  [[nodiscard]] bool faulted() const noexcept { return io != WheelIo::kOk; }
  [[nodiscard]] bool operational() const noexcept {
    return io == WheelIo::kOk && phase == WheelPhase::kOperational;
  }
};

inline WheelCycle wheel_cycle(WheelCommandSink& sink, double left_mps, double right_mps,
                              double now_s) noexcept {
  sink.activate(now_s);
  WheelFeedback fb;
  (void)sink.read(now_s, fb);
  WheelStatus st;
  const WheelIo io = sink.write(left_mps, right_mps, now_s, st);
  return {io, sink.wheel_phase(), st.left_sent_mps, st.right_sent_mps, st.sent, fb.faults};
}

}  // namespace ramp::hal
