// Wheel commands as two DBC-style signals (left, right), for controllers
// that are not CiA 402 (Roboteq-like scripts, Puma-style fixed point, ...):
// each cycle, each wheel's speed goes out as raw = (mps * counts_per_mps -
// offset) / scale in its frame; both signals share one frame when their ids
// match. No handshake: the state is operational unless the transport is
// closed or the bus is off.
#pragma once

#include <memory>

#include "ramp/hal/can/wheel_command.hpp"

namespace ramp::hal {

class SignalWheelDriver final : public WheelCommandSink {
 public:
  // Throws std::invalid_argument if a signal does not fit its frame or the
  // two overlap in a shared frame.
  SignalWheelDriver(const CanParams& params, std::unique_ptr<CanTransport> transport);
  WheelStatus command(double left_mps, double right_mps, double now_s) noexcept override;
  void stop(double now_s) noexcept override;
  const WheelCounters& counters() const noexcept override { return counters_; }
  WheelState state() const noexcept override { return state_; }

 private:
  bool send_speeds(double left_mps, double right_mps) noexcept;

  CanParams params_;
  std::unique_ptr<CanTransport> transport_;
  bool shared_frame_;
  WheelCounters counters_;
  WheelState state_ = WheelState::kStarting;
  bool closed_ = false;
  std::uint64_t last_bus_errors_ = 0, last_bus_off_ = 0;
};

}  // namespace ramp::hal
