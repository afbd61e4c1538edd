// Wheel commands as two DBC-style signals (left, right), for controllers
// that are not CiA 402 (Roboteq-like scripts, Puma-style fixed point, ...):
// each cycle, each wheel's speed goes out as raw = (mps * counts_per_mps -
// offset) / scale in its frame; both signals share one frame when their ids
// match. No handshake: the state is operational unless the transport is
// closed or the bus is off. A closed transport is reopened with back-off
// (recovery_backoff_min_s .. max_s), counted in link_losses / link_retries.
//
// Stopping when ramp dies is the controller's own job here: configure its
// command watchdog (Roboteq: ^RWD, in ms; Puma: the speed-set timeout) to
// can.command_timeout_s, so that it stops when these frames stop coming.
#pragma once

#include <atomic>
#include <memory>

#include "ramp/hal/can/link_recovery.hpp"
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
  const CanTransportCounters* transport_counters() const noexcept override {
    return &transport_->counters();
  }
  WheelState state() const noexcept override { return state_.load(std::memory_order_relaxed); }
  WheelPhase wheel_phase() const noexcept override {
    return link_.down()                          ? WheelPhase::kRecovering
           : state() == WheelState::kFault       ? WheelPhase::kFault
           : state() == WheelState::kOperational ? WheelPhase::kOperational
                                                 : WheelPhase::kBringUp;
  }

 private:
  bool send_speeds(double left_mps, double right_mps) noexcept;
  void recover(double now_s) noexcept;

  CanParams params_;
  std::unique_ptr<CanTransport> transport_;
  bool shared_frame_;
  WheelCounters counters_;
  std::atomic<WheelState> state_{WheelState::kStarting};
  LinkRecovery link_;
  bool closed_ = false;
  std::uint64_t last_bus_errors_ = 0, last_bus_off_ = 0;
};

}  // namespace ramp::hal
