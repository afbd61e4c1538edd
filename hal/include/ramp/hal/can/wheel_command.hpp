// The wheel-command sink the control loop talks to, whatever the protocol,
// with ros2_control's lifecycle (configure / activate / read / write /
// deactivate).
//
//   auto wheels = hal::make_wheel_driver(can_params);   // configure: may throw (bad params only)
//   wheels->activate(now_s);                            // enable the drives
//   each cycle (control thread):
//     hal::WheelFeedback fb;
//     wheels->read(now_s, fb);              // bus -> feedback; master heartbeat; liveness
//     if (fb.velocity_fresh()) -> planner's initial wheel speeds from fb.left_mps()/right_mps()
//     hal::WheelStatus st;
//     if (wheels->write(left_mps, right_mps, now_s, st) != hal::WheelIo::kOk) -> hold stopped
//   wheels->deactivate(now_s);                          // zero velocity, drives disabled
//
// read() and write() are noexcept and allocation-free: they read what
// the bus answered, advance the protocol state machine (NMT, SDO
// configuration, CiA 402 controlword, link recovery) and send the commands.
// Non-finite or out-of-limit commands are clamped (non-finite -> 0) and
// counted; such values are never sent.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>

#include "ramp/hal/can/can_counters.hpp"
#include "ramp/hal/can/can_params.hpp"
#include "ramp/hal/can/can_transport.hpp"
#include "ramp/hal/can/wheel_feedback.hpp"

namespace ramp::hal {

struct WheelStatus {
  double left_sent_mps = 0.0, right_sent_mps = 0.0;  // what went out this cycle, after clamping
  bool sent = false;                                 // velocity frames went out this cycle
};

// ros2_control's return_type: kError: a drive is faulted (hold stopped, the
// fault-reset policy applies); kDeactivate: the link is down and being
// recovered (hold stopped; nothing reaches the wheels).
enum class WheelIo : std::uint8_t { kOk, kError, kDeactivate };
const char* to_string(WheelIo r) noexcept;

class WheelCommandSink {
 public:
  virtual ~WheelCommandSink() = default;
  virtual void activate(double now_s) noexcept = 0;
  // Zero velocity, drives disabled (CiA 402 Shutdown): after the controlled stop.
  virtual void deactivate(double now_s) noexcept = 0;
  virtual WheelIo read(double now_s, WheelFeedback& out) noexcept = 0;
  virtual WheelIo write(double left_mps, double right_mps, double now_s,
                        WheelStatus& out) noexcept = 0;
  virtual const WheelCounters& counters() const noexcept = 0;
  virtual WheelPhase wheel_phase() const noexcept = 0;
  // Operator fault reset (policy "operator"): any thread; acted on by the
  // next write(). False if the policy does not allow it.
  virtual bool request_fault_reset() noexcept { return false; }
  // The bus side's counters (sent, dropped, error frames, reopens), for the
  // report; nullptr for sinks without a CAN transport.
  virtual const CanTransportCounters* transport_counters() const noexcept { return nullptr; }
};

// Protocol by params.protocol over the given transport.
std::unique_ptr<WheelCommandSink> make_wheel_command_sink(const CanParams& params,
                                                          std::unique_ptr<CanTransport> transport);
// Transport too, by params.transport (throws when the peer is not there).
std::unique_ptr<WheelCommandSink> make_wheel_command_sink(const CanParams& params);
// For the robot: the transport reconnects by itself (make_reconnecting_can_transport),
// so a missing peer at start-up is phase kRecovering, not an exception.
std::unique_ptr<WheelCommandSink> make_wheel_driver(const CanParams& params);

// "left drive (node 1): fault, error 0x2310 (current)" or "" when no drive is
// faulted; for the status line and the final report. Writes at most cap bytes
// (NUL-terminated); returns the length. Allocation-free.
std::size_t format_wheel_fault(const WheelFeedback& fb, const CanParams& params, char* buf,
                               std::size_t cap) noexcept;

// Clamps one wheel command to +-limit; non-finite becomes 0. Counts in `c`.
double sanitize_wheel_command(double mps, double limit_mps, WheelCounters& c) noexcept;

}  // namespace ramp::hal
