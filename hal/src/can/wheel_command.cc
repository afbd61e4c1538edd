#include "ramp/hal/can/wheel_command.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "ramp/hal/can/cia402_commissioning.hpp"
#include "ramp/hal/can/cia402_driver.hpp"
#include "ramp/hal/can/signal_driver.hpp"

namespace ramp::hal {

const char* to_string(WheelPhase p) noexcept {
  switch (p) {
    case WheelPhase::kInactive:
      return "inactive";
    case WheelPhase::kBringUp:
      return "bring-up";
    case WheelPhase::kOperational:
      return "operational";
    case WheelPhase::kFault:
      return "drive fault";
    case WheelPhase::kRecovering:
      return "link down, recovering";
  }
  return "?";
}

const char* to_string(WheelIo r) noexcept {
  switch (r) {
    case WheelIo::kOk:
      return "ok";
    case WheelIo::kError:
      return "error";
    case WheelIo::kDeactivate:
      return "deactivate";
  }
  return "?";
}

namespace {

// "left drive (node 1): not enabled, quick_stop_decel (0x6085) refused, abort 0x06090030".
std::size_t format_commissioning_fault(const CommissioningFault& f, const char* side, int node,
                                       char* buf, std::size_t cap) noexcept {
  const char* name = commissioned_object_name(f.index);
  const auto index = static_cast<unsigned>(f.index);
  int n = 0;
  switch (f.kind) {
    case CommissioningFault::Kind::kRefused:
      n = std::snprintf(buf, cap,
                        "%s drive (node %d): not enabled, %s (0x%04X) refused, abort "
                        "0x%08X",
                        side, node, name, index, static_cast<unsigned>(f.abort_code));
      break;
    case CommissioningFault::Kind::kMismatch:
      n = std::snprintf(buf, cap, "%s drive (node %d): not enabled, %s (0x%04X) reads %u, wrote %u",
                        side, node, name, index, static_cast<unsigned>(f.read),
                        static_cast<unsigned>(f.wrote));
      break;
    default:
      n = std::snprintf(buf, cap, "%s drive (node %d): not enabled, %s (0x%04X) unreadable", side,
                        node, name, index);
      break;
  }
  return n < 0 ? 0 : static_cast<std::size_t>(n);
}

}  // namespace

std::size_t format_wheel_fault(const WheelFeedback& fb, const CanParams& params, char* buf,
                               std::size_t cap) noexcept {
  if (cap == 0) return 0;
  buf[0] = '\0';
  if (fb.faulted_drive < 0 || fb.faulted_drive > 1) return 0;
  const DriveFeedback& d = fb.drives[static_cast<std::size_t>(fb.faulted_drive)];
  const bool left = fb.faulted_drive == 0;
  const int node = left ? params.left_node_id : params.right_node_id;
  if (d.commissioning.kind != CommissioningFault::Kind::kNone) {
    return format_commissioning_fault(d.commissioning, left ? "left" : "right", node, buf, cap);
  }
  const char* what = d.heartbeat_fresh ? cia402::to_string(d.state) : "heartbeat lost";
  const int n =
      d.error_code != 0
          ? std::snprintf(buf, cap, "%s drive (node %d): %s, error 0x%04X (%s)",
                          left ? "left" : "right", node, what, static_cast<unsigned>(d.error_code),
                          cia402::error_code_class(d.error_code))
          : std::snprintf(buf, cap, "%s drive (node %d): %s", left ? "left" : "right", node, what);
  return n < 0 ? 0 : static_cast<std::size_t>(n);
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

std::unique_ptr<WheelCommandSink> make_wheel_driver(const CanParams& params) {
  return make_wheel_command_sink(params, make_reconnecting_can_transport(params));
}

}  // namespace ramp::hal
