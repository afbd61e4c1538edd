#include "ramp/hal/can/cia402_driver.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ramp::hal {
namespace {

std::int32_t to_counts(double mps, double counts_per_mps) noexcept {
  const double c = std::nearbyint(mps * counts_per_mps);
  if (c > 2147483647.0) return 2147483647;
  if (c < -2147483648.0) return -2147483647 - 1;
  return static_cast<std::int32_t>(c);
}

}  // namespace

Cia402WheelDriver::Cia402WheelDriver(const CanParams& params,
                                     std::unique_ptr<CanTransport> transport)
    : params_(params), transport_(std::move(transport)) {
  if (params.left_node_id == params.right_node_id) {
    throw std::invalid_argument("can: left_node_id and right_node_id must differ");
  }
  nodes_[0].id = static_cast<std::uint8_t>(params.left_node_id);
  nodes_[1].id = static_cast<std::uint8_t>(params.right_node_id);
}

bool Cia402WheelDriver::send(const CanFrame& f) noexcept {
  const CanIo r = transport_->send(f);
  if (r == CanIo::kClosed) closed_ = true;
  if (r != CanIo::kOk) {
    ++counters_.send_failures;
    return false;
  }
  return true;
}

bool Cia402WheelDriver::send_sdo(Node& n, std::uint16_t index, std::uint8_t sub,
                                 std::uint32_t value, int bytes, double now_s) noexcept {
  std::uint8_t d[8] = {};
  d[0] = bytes == 1 ? cia402::kSdoWrite1 : bytes == 2 ? cia402::kSdoWrite2 : cia402::kSdoWrite4;
  put_le(d + 1, index, 2);
  d[3] = sub;
  put_le(d + 4, value, bytes);
  if (!send(make_frame(cia402::kSdoRxBase + n.id, d, 8))) return false;
  n.sdo_pending = true;
  n.sdo_index = index;
  n.sdo_sent_s = now_s;
  return true;
}

bool Cia402WheelDriver::send_controlword(Node& n, std::uint16_t cw, std::int32_t velocity,
                                         double now_s) noexcept {
  n.last_cw = cw;
  n.last_cw_sent_s = now_s;
  if (params_.velocity_channel == Cia402Channel::kRpdo) {
    std::uint8_t d[6];
    put_le(d, cw, 2);
    put_le(d + 2, static_cast<std::uint32_t>(velocity), 4);
    return send(make_frame(cia402::kRpdo1Base + n.id, d, 6));
  }
  if (n.sdo_pending) return false;
  return send_sdo(n, cia402::kControlword, 0, cw, 2, now_s);
}

void Cia402WheelDriver::enter(Node& n, Phase p, double now_s) noexcept {
  n.phase = p;
  n.phase_since_s = now_s;
  n.sdo_pending = false;
  n.last_cw_sent_s = -1e9;
}

void Cia402WheelDriver::on_frame(const CanFrame& f, double now_s) noexcept {
  const std::uint32_t id = frame_id(f);
  for (Node& n : nodes_) {
    if (id == cia402::kHeartbeatBase + n.id && f.can_dlc >= 1) {
      n.last_heartbeat_s = now_s;
      if (f.data[0] == 0x00 && n.phase != Phase::kNmtStart)
        enter(n, Phase::kNmtStart, now_s);  // rebooted
      return;
    }
    if (id == cia402::kTpdo1Base + n.id && f.can_dlc >= 2) {
      n.statusword = static_cast<std::uint16_t>(get_le(f.data, 2));
      n.have_statusword = true;
      return;
    }
    if (id == cia402::kSdoTxBase + n.id && f.can_dlc >= 4) {
      const std::uint16_t index = static_cast<std::uint16_t>(get_le(f.data + 1, 2));
      if (!n.sdo_pending || index != n.sdo_index) {
        ++counters_.unexpected_frames;
        return;
      }
      n.sdo_pending = false;
      if (index == cia402::kProducerHeartbeatTime) {
        // A drive without 0x1017 (abort) may still send heartbeats: go on.
        if (f.data[0] == cia402::kSdoAbort) ++counters_.sdo_aborts;
        n.heartbeat_configured = true;
      } else if (f.data[0] == cia402::kSdoAbort) {
        ++counters_.sdo_aborts;
      } else if (f.data[0] == cia402::kSdoWriteAck && index == cia402::kModesOfOperation &&
                 n.phase == Phase::kSetMode) {
        enter(n, Phase::kEnable, now_s);
      }
      return;
    }
  }
  ++counters_.unexpected_frames;
}

void Cia402WheelDriver::drain(double now_s) noexcept {
  CanFrame f;
  for (int i = 0; i < 256; ++i) {  // bounded: a babbling bus cannot stall the loop
    const CanIo r = transport_->receive(f);
    if (r == CanIo::kClosed) {
      closed_ = true;
      break;
    }
    if (r != CanIo::kOk) break;
    on_frame(f, now_s);
  }
  const auto& tc = transport_->counters();
  const std::uint64_t errs = tc.error_frames;
  counters_.bus_errors += errs - last_bus_errors_;
  last_bus_errors_ = errs;
  // A bus-off this cycle is a fault even if frames flow again right after.
  bus_off_now_ = tc.bus_off != last_bus_off_;
  last_bus_off_ = tc.bus_off;
}

void Cia402WheelDriver::step(Node& n, std::int32_t velocity, double now_s, bool& sent) noexcept {
  if (n.phase_since_s < 0) n.phase_since_s = now_s;
  // Liveness: the drive's heartbeat (or the first one, counted from start).
  if (params_.heartbeat_timeout_s > 0.0) {
    const double since = n.last_heartbeat_s >= 0 ? n.last_heartbeat_s : n.phase_since_s;
    if (now_s - since > params_.heartbeat_timeout_s) {
      if (!n.faulted) ++counters_.heartbeat_timeouts;
      n.faulted = true;
      if (n.phase != Phase::kNmtStart) enter(n, Phase::kNmtStart, now_s);
      n.last_heartbeat_s = now_s;  // wait one more period before counting again
    }
  }
  if (n.sdo_pending && now_s - n.sdo_sent_s > params_.sdo_timeout_s) {
    ++counters_.sdo_timeouts;
    n.sdo_pending = false;  // resent below by the phase logic
  }
  switch (n.phase) {
    case Phase::kNmtStart: {
      n.heartbeat_configured = false;
      const std::uint8_t d[2] = {cia402::kNmtStart, n.id};
      if (send(make_frame(cia402::kNmtId, d, 2))) enter(n, Phase::kSetMode, now_s);
      break;
    }
    case Phase::kSetMode:
      if (!n.sdo_pending && !n.heartbeat_configured && params_.heartbeat_timeout_s > 0.0) {
        // Ask for a heartbeat 4x faster than our timeout.
        const auto ms =
            static_cast<std::uint32_t>(std::max(1.0, params_.heartbeat_timeout_s * 250.0));
        send_sdo(n, cia402::kProducerHeartbeatTime, 0, ms, 2, now_s);
      } else if (!n.sdo_pending && (n.heartbeat_configured || params_.heartbeat_timeout_s <= 0.0) &&
                 now_s - n.sdo_sent_s >= (counters_.sdo_aborts > 0 ? params_.state_retry_s : 0.0)) {
        send_sdo(n, cia402::kModesOfOperation, 0, static_cast<std::uint8_t>(params_.cia402_mode), 1,
                 now_s);
      }
      break;
    case Phase::kEnable: {
      if (!n.have_statusword) {
        if (now_s - n.last_cw_sent_s >= params_.state_retry_s) {
          send_controlword(n, cia402::kCwShutdown, 0, now_s);
        }
        break;
      }
      std::uint16_t cw = 0;
      switch (cia402::decode_statusword(n.statusword)) {
        case cia402::DriveState::kFault:
        case cia402::DriveState::kFaultReaction:
          if (!n.faulted) ++counters_.drive_faults;
          n.faulted = true;
          // Fault reset acts on the rising edge of bit 7: alternate 0 / 0x80.
          cw = n.last_cw == cia402::kCwFaultReset ? 0 : cia402::kCwFaultReset;
          break;
        case cia402::DriveState::kSwitchOnDisabled:
        case cia402::DriveState::kNotReady:
        case cia402::DriveState::kQuickStop:
          cw = cia402::kCwShutdown;
          break;
        case cia402::DriveState::kReadyToSwitchOn:
          cw = cia402::kCwSwitchOn;
          break;
        case cia402::DriveState::kSwitchedOn:
          cw = cia402::kCwEnableOperation;
          break;
        case cia402::DriveState::kOperationEnabled:
          n.faulted = false;
          enter(n, Phase::kRun, now_s);
          break;
        default:
          cw = cia402::kCwShutdown;
          break;
      }
      if (n.phase == Phase::kEnable &&
          (cw != n.last_cw || now_s - n.last_cw_sent_s >= params_.state_retry_s)) {
        send_controlword(n, cw, 0, now_s);
      }
      if (n.phase != Phase::kRun) break;
      [[fallthrough]];
    }
    case Phase::kRun: {
      if (n.have_statusword &&
          cia402::decode_statusword(n.statusword) != cia402::DriveState::kOperationEnabled) {
        enter(n, Phase::kEnable, now_s);  // dropped out (fault, quick stop): bring it back
        break;
      }
      bool ok;
      if (params_.velocity_channel == Cia402Channel::kRpdo) {
        ok = send_controlword(n, cia402::kCwEnableOperation, velocity, now_s);
      } else {
        ok = !n.sdo_pending && send_sdo(n, cia402::kTargetVelocity, 0,
                                        static_cast<std::uint32_t>(velocity), 4, now_s);
      }
      if (ok) {
        ++counters_.commands_sent;
        sent = true;
      }
      break;
    }
  }
}

WheelStatus Cia402WheelDriver::command(double left_mps, double right_mps, double now_s) noexcept {
  ++counters_.cycles;
  drain(now_s);
  WheelStatus st;
  st.left_sent_mps = sanitize_wheel_command(left_mps, params_.max_wheel_mps, counters_);
  st.right_sent_mps = sanitize_wheel_command(right_mps, params_.max_wheel_mps, counters_);
  const double sign[2] = {params_.invert_left ? -1.0 : 1.0, params_.invert_right ? -1.0 : 1.0};
  const double mps[2] = {st.left_sent_mps, st.right_sent_mps};
  bool sent[2] = {false, false};
  if (!closed_) {
    for (int w = 0; w < 2; ++w) {
      step(nodes_[w], to_counts(sign[w] * mps[w], params_.counts_per_mps), now_s, sent[w]);
    }
  }
  st.sent = sent[0] && sent[1];
  const bool running = nodes_[0].phase == Phase::kRun && nodes_[1].phase == Phase::kRun;
  const bool fault =
      closed_ || nodes_[0].faulted || nodes_[1].faulted || transport_->bus_off() || bus_off_now_;
  state_ = fault ? WheelState::kFault : running ? WheelState::kOperational : WheelState::kStarting;
  st.state = state_;
  if (!st.sent) st.left_sent_mps = st.right_sent_mps = 0.0;
  return st;
}

void Cia402WheelDriver::stop(double now_s) noexcept {
  for (Node& n : nodes_) {
    if (n.phase == Phase::kRun) {
      if (params_.velocity_channel == Cia402Channel::kRpdo) {
        send_controlword(n, cia402::kCwEnableOperation, 0, now_s);
        send_controlword(n, cia402::kCwShutdown, 0, now_s);
      } else {
        send_sdo(n, cia402::kTargetVelocity, 0, 0, 4, now_s);
      }
    }
    enter(n, Phase::kEnable, now_s);
  }
}

}  // namespace ramp::hal
