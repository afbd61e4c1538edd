// The wheel-command sink the control loop talks to, whatever the protocol.
//
//   auto wheels = hal::make_wheel_command_sink(can_params);   // configure: may throw
//   each cycle (control thread):
//     hal::WheelStatus st = wheels->command(left_mps, right_mps, now_s);
//     if (st.state == hal::WheelState::kFault) -> stop planning / report
//
// command() is noexcept and allocation-free: it reads what the bus answered,
// advances the protocol state machine (NMT, CiA 402 controlword, SDO
// handshakes) and sends the commands. Non-finite or out-of-limit commands
// are clamped (non-finite -> 0) and counted; such values are never sent.
// stop() sends zero velocity once (and disables CiA 402 drives).
#pragma once

#include <cstdint>
#include <memory>

#include "ramp/hal/can/can_params.hpp"
#include "ramp/hal/can/can_transport.hpp"

namespace ramp::hal {

enum class WheelState : std::uint8_t {
  kStarting,     // bringing the drives up (CiA 402: NMT, mode, controlword sequence)
  kOperational,  // commands reach the drives
  kFault,        // drive fault / heartbeat lost / transport closed: recovering
};
const char* to_string(WheelState s) noexcept;

struct WheelCounters {
  std::uint64_t cycles = 0;
  std::uint64_t commands_sent = 0;  // velocity frames sent (per wheel)
  std::uint64_t clamped = 0;        // out-of-limit commands clamped
  std::uint64_t non_finite = 0;     // NaN / inf commands replaced by 0
  std::uint64_t send_failures = 0;  // transport refused a frame
  std::uint64_t drive_faults = 0;   // CiA 402 fault state seen
  std::uint64_t heartbeat_timeouts = 0;
  std::uint64_t sdo_timeouts = 0;
  std::uint64_t sdo_aborts = 0;
  std::uint64_t unexpected_frames = 0;  // frames nobody expected (ignored)
  std::uint64_t bus_errors = 0;         // error frames / bus-off seen by the transport
};

struct WheelStatus {
  WheelState state = WheelState::kStarting;
  double left_sent_mps = 0.0, right_sent_mps = 0.0;  // what went out this cycle, after clamping
  bool sent = false;                                 // velocity frames went out this cycle
};

class WheelCommandSink {
 public:
  virtual ~WheelCommandSink() = default;
  virtual WheelStatus command(double left_mps, double right_mps, double now_s) noexcept = 0;
  virtual void stop(double now_s) noexcept = 0;
  virtual const WheelCounters& counters() const noexcept = 0;
  virtual WheelState state() const noexcept = 0;
};

// Protocol by params.protocol over the given transport.
std::unique_ptr<WheelCommandSink> make_wheel_command_sink(const CanParams& params,
                                                          std::unique_ptr<CanTransport> transport);
// Transport too, by params.transport.
std::unique_ptr<WheelCommandSink> make_wheel_command_sink(const CanParams& params);

// Clamps one wheel command to +-limit; non-finite becomes 0. Counts in `c`.
double sanitize_wheel_command(double mps, double limit_mps, WheelCounters& c) noexcept;

}  // namespace ramp::hal
