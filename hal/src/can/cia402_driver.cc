#include "ramp/hal/can/cia402_driver.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace ramp::hal {
namespace {

using cia402::DriveState;

std::int32_t to_counts(double mps, double counts_per_mps) noexcept {
  const double c = std::nearbyint(mps * counts_per_mps);
  if (!(c == c)) return 0;
  if (c > 2147483647.0) return 2147483647;
  if (c < -2147483648.0) return -2147483647 - 1;
  return static_cast<std::int32_t>(c);
}

bool in_fault(DriveState s) noexcept {
  return s == DriveState::kFault || s == DriveState::kFaultReaction;
}

}  // namespace

Cia402WheelDriver::Cia402WheelDriver(const CanParams& params,
                                     std::unique_ptr<CanTransport> transport)
    : params_(params),
      transport_(std::move(transport)),
      layout_(Cia402Layout::from(params)),
      feedback_counts_per_mps_(params.feedback_counts_per_mps > 0.0 ? params.feedback_counts_per_mps
                                                                    : params.counts_per_mps),
      link_(params.recovery_backoff_min_s, params.recovery_backoff_max_s) {
  if (!transport_) throw std::invalid_argument("can: no transport");
  if (params.left_node_id == params.right_node_id) {
    throw std::invalid_argument("can: left_node_id and right_node_id must differ");
  }
  if (params.master_node_id == params.left_node_id ||
      params.master_node_id == params.right_node_id) {
    throw std::invalid_argument("can: master_node_id must differ from the drives' node ids");
  }
  if (params.consumer_heartbeat_timeout_s > 0.0 &&
      !(params.master_heartbeat_period_s > 0.0 &&
        params.consumer_heartbeat_timeout_s >= 2.0 * params.master_heartbeat_period_s)) {
    // One late beat must not stop the robot: the drives wait at least two.
    throw std::invalid_argument(
        "can: consumer_heartbeat_timeout_s needs master_heartbeat_period_s > 0 and at least "
        "twice that period");
  }
  if (params.tpdo_status_base == params.tpdo_velocity_base && params.tpdo_velocity_offset_B < 2) {
    throw std::invalid_argument(
        "can: velocity shares the statusword's TPDO: tpdo_velocity_offset_B must be >= 2");
  }
  for (std::size_t w = 0; w < 2; ++w) {
    nodes_[w].id = layout_.node_ids[w];
  }
}

bool Cia402WheelDriver::send(const CanFrame& f) noexcept {
  const CanIo r = transport_->send(f);
  if (r == CanIo::kOk) {
    link_.send_ok();
    return true;
  }
  ++counters_.send_failures;
  faults_ |= kWheelFaultSendRefused;
  if (r == CanIo::kClosed) closed_ = true;
  if (link_.send_failed()) sends_failing_ = true;
  return false;
}

bool Cia402WheelDriver::send_sdo(Node& n, std::uint16_t index, std::uint8_t sub,
                                 std::uint32_t value, int bytes, double now_s) noexcept {
  const wire::Sdo request{cia402::sdo_write_command(bytes), index, sub,
                          value & cia402::sdo_value_mask(bytes)};
  return send_sdo(n, request, now_s);
}

bool Cia402WheelDriver::send_sdo(Node& n, const wire::Sdo& request, double now_s) noexcept {
  std::uint8_t d[8];
  std::memcpy(d, &request, sizeof d);
  if (!send(make_frame(cia402::kSdoRxBase + n.id, d, 8))) return false;
  n.sdo_pending = true;
  n.sdo_index = request.index;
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
  if (p == Phase::kNmtStart) {
    commissioning_.restart(wheel_of(n));
    n.fb.commissioning = {};
  }
}

void Cia402WheelDriver::on_sdo_answer(Node& n, const wire::Sdo& a, double now_s) noexcept {
  if (!n.sdo_pending || a.index != n.sdo_index) {
    ++counters_.unexpected_frames;
    return;
  }
  n.sdo_pending = false;
  if (a.command == cia402::kSdoAbort) ++counters_.sdo_aborts;
  if (n.phase == Phase::kConfigure) commissioning_.on_answer(wheel_of(n), a, now_s);
}

void Cia402WheelDriver::on_frame(const CanFrame& f, double now_s) noexcept {
  // ramp is the only NMT master: another beat on its COB-ID keeps the drives'
  // consumer heartbeat alive after ramp dies.
  if ((f.can_id & (CAN_EFF_FLAG | CAN_ERR_FLAG | CAN_RTR_FLAG)) == 0 &&
      frame_id(f) == cia402::kHeartbeatBase + static_cast<std::uint32_t>(params_.master_node_id)) {
    ++counters_.foreign_master_heartbeats;
    faults_ |= kWheelFaultForeignMaster;
    return;
  }
  const Cia402Message m = decode_cia402_frame(f, layout_);
  if (m.parts == 0) {
    ++counters_.unexpected_frames;
    return;
  }
  if (m.parts & Cia402Message::kMalformed) {
    ++counters_.malformed_frames;
    return;
  }
  Node& n = nodes_[static_cast<std::size_t>(m.wheel)];
  const double sign = (m.wheel == 0 ? params_.invert_left : params_.invert_right) ? -1.0 : 1.0;
  if (m.parts & Cia402Message::kHeartbeat) {
    n.fb.heartbeat_stamp_s = now_s;
    n.fb.nmt_state = m.nmt_state;
    if (link_.down()) heard_while_down_ = true;
    if (m.nmt_state == cia402::kNmtBootUp && n.phase != Phase::kNmtStart) {
      enter(n, Phase::kNmtStart, now_s);  // rebooted: it forgot its configuration
    } else if (n.phase == Phase::kRun && m.nmt_state != cia402::kNmtOperational) {
      faults_ |= kWheelFaultNmtNotOperational;  // stopped or pre-operational: PDOs are off
    }
  }
  if (m.parts & Cia402Message::kStatusword) {
    n.fb.statusword = m.statusword;
    n.fb.state = cia402::decode_statusword(m.statusword);
    n.fb.status_stamp_s = now_s;
    n.have_statusword = true;
  }
  if (m.parts & Cia402Message::kVelocity) {
    n.fb.velocity_mps = sign * static_cast<double>(m.velocity_counts) / feedback_counts_per_mps_;
    n.fb.velocity_stamp_s = now_s;
  }
  if (m.parts & Cia402Message::kEmergency) {
    // Error code 0 is "error reset / no error" (the fault was cleared).
    if (m.error_code != 0) ++counters_.emergencies;
    n.fb.error_code = m.error_code;
    n.fb.error_register = m.error_register;
  }
  if (m.parts & Cia402Message::kSdoAnswer) on_sdo_answer(n, m.sdo, now_s);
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
  const std::uint64_t errs = tc.error_frames.load();
  counters_.bus_errors += errs - last_bus_errors_;
  last_bus_errors_ = errs;
  // A bus-off this cycle is a fault even if frames flow again right after.
  bus_off_now_ = tc.bus_off.load() != last_bus_off_;
  last_bus_off_ = tc.bus_off.load();
}

void Cia402WheelDriver::check_liveness(double now_s) noexcept {
  if (params_.heartbeat_timeout_s <= 0.0) return;
  int silent = 0;
  for (Node& n : nodes_) {
    if (n.phase_since_s < 0) n.phase_since_s = now_s;
    // The drive's heartbeat, or (before the first one) the time since start.
    const double since = std::max(n.fb.heartbeat_stamp_s, n.phase_since_s);
    if (now_s - since <= params_.heartbeat_timeout_s) continue;
    ++silent;
    if (!n.heartbeat_lost) ++counters_.heartbeat_timeouts;
    n.heartbeat_lost = true;
    enter(n, Phase::kNmtStart, now_s);  // waits one more timeout before counting again
  }
  // Both silent: not two broken drives but a dead link.
  if (silent == 2 && !link_.down()) {
    ++counters_.link_losses;
    link_.lost(now_s);
  }
}

void Cia402WheelDriver::restart_nodes(double now_s) noexcept {
  for (Node& n : nodes_) {
    enter(n, Phase::kNmtStart, now_s);
    n.have_statusword = false;
  }
}

void Cia402WheelDriver::recover(double now_s) noexcept {
  const bool due = link_.retry_due(now_s) || (heard_while_down_ && !closed_);
  heard_while_down_ = false;
  if (!due) return;
  ++counters_.link_retries;
  sends_failing_ = false;
  if (closed_ || !transport_->is_open()) {
    if (!transport_->reopen()) {
      link_.retry_failed(now_s);
      return;
    }
    closed_ = false;
  }
  link_.retrying();
  restart_nodes(now_s);
}

// On absolute deadlines (next += period), not "period since the last beat":
// the caller's tick (the control cycle) is coarse, and measuring from the beat
// stretched the period by half when the tick was as long as the period, with a
// little jitter (docs/results/platform.md "CiA 402 master heartbeat"). A
// beat goes out at the first call past its deadline, one per call, so a beat
// late by up to a period is caught up by the next call and the mean period
// is the configured one. Two or more periods behind (a long cycle, the link
// down) skips the missed deadlines on the grid instead of sending a burst.
void Cia402WheelDriver::beat(double now_s) noexcept {
  const double period_s = params_.master_heartbeat_period_s;
  if (period_s <= 0.0 || closed_ || now_s < next_master_beat_s_) return;
  next_master_beat_s_ =
      std::isfinite(next_master_beat_s_) ? next_master_beat_s_ + period_s : now_s + period_s;
  if (now_s - next_master_beat_s_ >= period_s) {
    next_master_beat_s_ += period_s * (std::floor((now_s - next_master_beat_s_) / period_s) + 1.0);
  }
  const std::uint8_t s = cia402::kNmtOperational;
  if (send(make_frame(cia402::kHeartbeatBase + static_cast<std::uint32_t>(params_.master_node_id),
                      &s, 1))) {
    ++counters_.master_heartbeats;
  }
}

void Cia402WheelDriver::configure(Node& n, double now_s) noexcept {
  if (n.sdo_pending) return;
  wire::Sdo request;
  switch (commissioning_.next(wheel_of(n), now_s, request)) {
    case Cia402Commissioning::Next::kSend:
      send_sdo(n, request, now_s);
      break;
    case Cia402Commissioning::Next::kDone:
      enter(n, Phase::kEnable, now_s);
      break;
    case Cia402Commissioning::Next::kFailed:  // not enabled: faulted with the reason
      n.fb.commissioning = commissioning_.failure(wheel_of(n));
      break;
    case Cia402Commissioning::Next::kWait:
      break;
  }
}

bool Cia402WheelDriver::may_reset_fault(Node& n) noexcept {
  bool may = false;
  switch (params_.fault_reset) {
    case FaultResetPolicy::kAutomatic:
      may = automatic_resets_ < params_.fault_reset_max;
      if (may) ++automatic_resets_;
      break;
    case FaultResetPolicy::kOperator:
      may = reset_now_;
      reset_now_ = false;  // one request, one reset
      break;
    case FaultResetPolicy::kNever:
      break;
  }
  if (!may && !n.refusal_counted) {
    ++counters_.fault_resets_refused;
    n.refusal_counted = true;
  }
  return may;
}

void Cia402WheelDriver::handle_fault(Node& n, double now_s) noexcept {
  if (!n.fault_episode) {
    n.fault_episode = true;
    n.refusal_counted = false;
    ++counters_.drive_faults;
  }
  if (n.last_cw == cia402::kCwFaultReset) {
    // A reset went out. The drive acts on the rising edge of bit 7: if it is
    // still faulted after a while, drop the bit so that a next reset is an edge.
    if (now_s - n.last_cw_sent_s >= params_.state_retry_s) send_controlword(n, 0x0000, 0, now_s);
    return;
  }
  if (!may_reset_fault(n)) return;  // hold: the fault stays (drive without torque)
  ++counters_.fault_resets;
  send_controlword(n, cia402::kCwFaultReset, 0, now_s);
}

void Cia402WheelDriver::enable(Node& n, double now_s) noexcept {
  if (!n.have_statusword) {
    if (active_ && now_s - n.last_cw_sent_s >= params_.state_retry_s) {
      send_controlword(n, cia402::kCwShutdown, 0, now_s);
    }
    return;
  }
  const DriveState ds = n.fb.state;
  if (!in_fault(ds)) n.fault_episode = false;
  if (ds != DriveState::kQuickStop) n.quick_stop_episode = false;
  if (in_fault(ds)) {
    handle_fault(n, now_s);
    return;
  }
  int cw = -1;  // -1: nothing to send
  if (ds == DriveState::kQuickStop) {
    if (!n.quick_stop_episode) ++counters_.quick_stops;
    n.quick_stop_episode = true;
    cw = 0x0000;  // disable voltage: quick stop active -> switch on disabled
  } else if (!active_) {
    // Inactive: leave the drive ready but without torque.
    if (ds == DriveState::kSwitchedOn || ds == DriveState::kOperationEnabled) {
      cw = cia402::kCwShutdown;
    }
  } else if (ds == DriveState::kReadyToSwitchOn) {
    cw = cia402::kCwSwitchOn;
  } else if (ds == DriveState::kSwitchedOn) {
    cw = cia402::kCwEnableOperation;
  } else if (ds == DriveState::kOperationEnabled) {
    n.heartbeat_lost = false;
    n.fb.error_code = 0;
    enter(n, Phase::kRun, now_s);
    return;
  } else {
    cw = cia402::kCwShutdown;
  }
  if (cw >= 0 && (cw != n.last_cw || now_s - n.last_cw_sent_s >= params_.state_retry_s)) {
    send_controlword(n, static_cast<std::uint16_t>(cw), 0, now_s);
  }
}

void Cia402WheelDriver::step(Node& n, std::int32_t velocity, double now_s, bool& sent) noexcept {
  if (n.sdo_pending && now_s - n.sdo_sent_s > params_.sdo_timeout_s) {
    ++counters_.sdo_timeouts;
    n.sdo_pending = false;  // resent below by the phase logic
  }
  switch (n.phase) {
    case Phase::kNmtStart: {
      const std::uint8_t d[2] = {cia402::kNmtStart, n.id};
      if (send(make_frame(cia402::kNmtId, d, 2))) enter(n, Phase::kConfigure, now_s);
      break;
    }
    case Phase::kConfigure:
      configure(n, now_s);
      break;
    case Phase::kEnable:
      enable(n, now_s);
      if (n.phase != Phase::kRun) break;
      [[fallthrough]];
    case Phase::kRun: {
      if (!active_ || (n.have_statusword && n.fb.state != DriveState::kOperationEnabled)) {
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

void Cia402WheelDriver::update_state(WheelFeedback* out, double now_s) noexcept {
  const bool running = nodes_[0].phase == Phase::kRun && nodes_[1].phase == Phase::kRun;
  int faulted = -1;
  for (int w = 1; w >= 0; --w) {
    const Node& n = nodes_[static_cast<std::size_t>(w)];
    if ((n.have_statusword && in_fault(n.fb.state)) || n.heartbeat_lost ||
        n.fb.commissioning.kind != CommissioningFault::Kind::kNone) {
      faulted = w;
    }
  }
  WheelPhase p = link_.down() || closed_ ? WheelPhase::kRecovering
                 : !active_              ? WheelPhase::kInactive
                 : faulted >= 0          ? WheelPhase::kFault
                 : running               ? WheelPhase::kOperational
                                         : WheelPhase::kBringUp;
  bus_fault_ = transport_->bus_off() || bus_off_now_;
  if (p == WheelPhase::kOperational) link_.up();
  wheel_phase_.store(p, std::memory_order_relaxed);
  if (out == nullptr) return;
  out->phase = p;
  out->stamp_s = now_s;
  out->faulted_drive = faulted;
  out->faults = static_cast<std::uint16_t>(faults_ | (bus_fault_ ? kWheelFaultBusOff : 0) |
                                           stale_feedback(now_s));
  faults_ = kWheelFaultNone;
  for (std::size_t w = 0; w < 2; ++w) {
    DriveFeedback& d = nodes_[w].fb;
    d.velocity_fresh = d.velocity_stamp_s >= 0 &&
                       now_s - d.velocity_stamp_s <= params_.feedback_timeout_s && !closed_;
    d.heartbeat_fresh =
        d.heartbeat_stamp_s >= 0 && (params_.heartbeat_timeout_s <= 0.0 ||
                                     now_s - d.heartbeat_stamp_s <= params_.heartbeat_timeout_s);
    out->drives[w] = d;
  }
  if (p == WheelPhase::kOperational && !out->velocity_fresh()) ++counters_.feedback_stale;
}

// A running drive that stopped sending its TPDOs (status and velocity)
// within feedback_timeout_s; a drive just entered kRun gets that long.
std::uint16_t Cia402WheelDriver::stale_feedback(double now_s) const noexcept {
  const double timeout_s = params_.feedback_timeout_s;
  std::uint16_t bits = kWheelFaultNone;
  for (const Node& n : nodes_) {
    if (n.phase != Phase::kRun || timeout_s <= 0.0 || now_s - n.phase_since_s <= timeout_s) {
      continue;
    }
    const auto stale = [&](double stamp_s) {
      return now_s - std::max(stamp_s, n.phase_since_s) > timeout_s;
    };
    if (stale(n.fb.status_stamp_s)) bits |= kWheelFaultStatusStale;
    if (stale(n.fb.velocity_stamp_s)) bits |= kWheelFaultVelocityStale;
  }
  return bits;
}

WheelIo Cia402WheelDriver::io() const noexcept {
  const WheelPhase p = wheel_phase_.load(std::memory_order_relaxed);
  return p == WheelPhase::kRecovering            ? WheelIo::kDeactivate
         : p == WheelPhase::kFault || bus_fault_ ? WheelIo::kError
                                                 : WheelIo::kOk;
}

void Cia402WheelDriver::activate(double now_s) noexcept {
  (void)now_s;
  active_ = true;
}

void Cia402WheelDriver::deactivate(double now_s) noexcept {
  for (Node& n : nodes_) {
    if (n.phase == Phase::kRun && !closed_) {
      if (params_.velocity_channel == Cia402Channel::kRpdo) {
        send_controlword(n, cia402::kCwEnableOperation, 0, now_s);
        send_controlword(n, cia402::kCwShutdown, 0, now_s);
      } else {
        send_sdo(n, cia402::kTargetVelocity, 0, 0, 4, now_s);
      }
    }
    if (n.phase == Phase::kRun) enter(n, Phase::kEnable, now_s);
  }
  active_ = false;
  update_state(nullptr, now_s);
}

bool Cia402WheelDriver::request_fault_reset() noexcept {
  if (params_.fault_reset != FaultResetPolicy::kOperator) return false;
  reset_requested_.store(true, std::memory_order_relaxed);
  return true;
}

WheelIo Cia402WheelDriver::read(double now_s, WheelFeedback& out) noexcept {
  ++counters_.cycles;
  drain(now_s);
  if (link_.down() || closed_ || sends_failing_) {
    if (!link_.down()) {  // just died (closed, or sends kept failing)
      ++counters_.link_losses;
      link_.lost(now_s);
    }
    recover(now_s);
  } else {
    check_liveness(now_s);
  }
  if (!link_.down()) beat(now_s);
  update_state(&out, now_s);
  return io();
}

WheelIo Cia402WheelDriver::write(double left_mps, double right_mps, double now_s,
                                 WheelStatus& st) noexcept {
  st = WheelStatus{};
  st.left_sent_mps = sanitize_wheel_command(left_mps, params_.max_wheel_mps, counters_);
  st.right_sent_mps = sanitize_wheel_command(right_mps, params_.max_wheel_mps, counters_);
  const double sign[2] = {params_.invert_left ? -1.0 : 1.0, params_.invert_right ? -1.0 : 1.0};
  const double mps[2] = {st.left_sent_mps, st.right_sent_mps};
  bool sent[2] = {false, false};
  reset_now_ = reset_requested_.exchange(false, std::memory_order_relaxed);
  if (!link_.down() && !closed_) {
    for (std::size_t w = 0; w < 2; ++w) {
      step(nodes_[w], to_counts(sign[w] * mps[w], params_.counts_per_mps), now_s, sent[w]);
    }
  }
  st.sent = sent[0] && sent[1];
  reset_now_ = false;  // an operator request applies to a fault present now, not a later one
  update_state(nullptr, now_s);
  if (!st.sent) st.left_sent_mps = st.right_sent_mps = 0.0;
  return io();
}

}  // namespace ramp::hal
