#include "ramp/hal/can/wheel_command.hpp"

#include <cmath>
#include <stdexcept>

#include "ramp/hal/can/cia402_driver.hpp"
#include "ramp/hal/can/signal_driver.hpp"

namespace ramp::hal {

const char* to_string(WheelState s) noexcept {
  switch (s) {
    case WheelState::kStarting:
      return "starting";
    case WheelState::kOperational:
      return "operational";
    case WheelState::kFault:
      return "fault";
  }
  return "?";
}

double sanitize_wheel_command(double mps, double limit_mps, WheelCounters& c) noexcept {
  if (!std::isfinite(mps)) {
    ++c.non_finite;
    return 0.0;
  }
  if (mps > limit_mps) {
    ++c.clamped;
    return limit_mps;
  }
  if (mps < -limit_mps) {
    ++c.clamped;
    return -limit_mps;
  }
  return mps;
}

std::unique_ptr<WheelCommandSink> make_wheel_command_sink(const CanParams& params,
                                                          std::unique_ptr<CanTransport> transport) {
  if (!transport) throw std::invalid_argument("can: no transport");
  if (params.protocol == CanProtocol::kCia402) {
    return std::make_unique<Cia402WheelDriver>(params, std::move(transport));
  }
  return std::make_unique<SignalWheelDriver>(params, std::move(transport));
}

std::unique_ptr<WheelCommandSink> make_wheel_command_sink(const CanParams& params) {
  return make_wheel_command_sink(params, make_can_transport(params));
}

}  // namespace ramp::hal
