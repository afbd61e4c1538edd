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
  void activate(double now_s) noexcept override { (void)now_s; }
  // Zero speed once (the controller's own watchdog stops it after that).
  void deactivate(double now_s) noexcept override;
  // Drains the bus (nothing is expected), reopens a closed transport.
  WheelIo read(double now_s, WheelFeedback& out) noexcept override;
  WheelIo write(double left_mps, double right_mps, double now_s,
                WheelStatus& out) noexcept override;
  const WheelCounters& counters() const noexcept override { return counters_; }
  const CanTransportCounters* transport_counters() const noexcept override {
    return &transport_->counters();
  }
  WheelPhase wheel_phase() const noexcept override {
    return phase_.load(std::memory_order_relaxed);
  }

 private:
  bool send_speeds(double left_mps, double right_mps) noexcept;
  void recover(double now_s) noexcept;

  CanParams params_;
  std::unique_ptr<CanTransport> transport_;
  bool shared_frame_;
  WheelCounters counters_;
  void update_phase(bool sent) noexcept;
  [[nodiscard]] WheelIo io() const noexcept;

  std::atomic<WheelPhase> phase_{WheelPhase::kBringUp};
  LinkRecovery link_;
  bool closed_ = false;
  std::uint64_t last_bus_errors_ = 0, last_bus_off_ = 0;
  bool bus_fault_ = false;  // bus-off now or since the last read()
  std::uint16_t faults_ = kWheelFaultNone;
};

}  // namespace ramp::hal
