#include "ramp/hal/can/fake_motor_controller.hpp"

#include <linux/can/error.h>

#include <algorithm>
#include <cmath>

#include "ramp/hal/can/can_signal_codec.hpp"

namespace ramp::hal {

using cia402::DriveState;

FakeCia402Drives::FakeCia402Drives(const CanParams& params, std::unique_ptr<CanTransport> t)
    : params_(params), transport_(std::move(t)) {
  drives_[0].id = static_cast<std::uint8_t>(params.left_node_id);
  drives_[1].id = static_cast<std::uint8_t>(params.right_node_id);
}

std::int32_t FakeCia402Drives::actual_of(const Drive& d) noexcept {
  return d.measured ? d.velocity_actual : d.demand_velocity;
}

void FakeCia402Drives::send_status(const Drive& d) noexcept {
  if (faults_.silent) return;
  const auto status_id = static_cast<std::uint32_t>(params_.tpdo_status_base) + d.id;
  const auto velocity_id = static_cast<std::uint32_t>(params_.tpdo_velocity_base) + d.id;
  std::uint8_t b[8] = {};
  put_le(b, cia402::statusword_of(d.state), 2);
  if (status_id == velocity_id) {  // one TPDO carries both
    put_le(b + params_.tpdo_velocity_offset_B, static_cast<std::uint32_t>(actual_of(d)), 4);
    transport_->send(make_frame(status_id, b, 8));
    return;
  }
  transport_->send(make_frame(status_id, b, 2));
  send_velocity(d);
}

// Velocity actual value 0x606C: the owner's measurement, else the demand
// (a drive that follows its demand at once).
void FakeCia402Drives::send_velocity(const Drive& d) noexcept {
  if (faults_.silent || faults_.no_velocity) return;
  std::uint8_t b[8] = {};
  put_le(b + params_.tpdo_velocity_offset_B, static_cast<std::uint32_t>(actual_of(d)), 4);
  transport_->send(make_frame(static_cast<std::uint32_t>(params_.tpdo_velocity_base) + d.id, b,
                              static_cast<std::uint8_t>(params_.tpdo_velocity_offset_B + 4)));
}

void FakeCia402Drives::send_emergency(const Drive& d, std::uint16_t code) noexcept {
  if (faults_.silent) return;
  std::uint8_t b[8] = {};
  put_le(b, code, 2);
  b[2] = code != 0 ? 0x01 : 0x00;  // error register: generic error
  transport_->send(make_frame(cia402::kEmcyBase + d.id, b, 8));
}

// CiA 301 heartbeat consumer: the timer starts with the first beat; on loss
// the drive takes its abort connection option (0x6007) once per loss.
void FakeCia402Drives::watch_master(Drive& d, double now_s) noexcept {
  const double timeout_s = static_cast<double>(d.consumer_entry & 0xFFFF) * 1e-3;
  if (timeout_s <= 0.0 || d.last_master_beat_s < 0 || d.master_lost) return;
  if (now_s - d.last_master_beat_s <= timeout_s) return;
  d.master_lost = true;
  ++d.master_loss_reactions;
  const bool enabled = d.state == DriveState::kOperationEnabled ||
                       d.state == DriveState::kSwitchedOn ||
                       d.state == DriveState::kReadyToSwitchOn;
  if (!enabled) return;
  d.target_velocity = 0;
  switch (d.abort_option) {
    case 3:
      if (d.state == DriveState::kOperationEnabled) {
        quick_stop(d);
      } else {
        d.state = DriveState::kSwitchOnDisabled;
      }
      break;
    case 2:
      d.state = DriveState::kSwitchOnDisabled;
      break;
    case 1:
      d.state = DriveState::kFault;
      send_emergency(d, 0x8130);  // heartbeat error
      break;
    default:
      break;
  }
  send_status(d);
}

// A stop on a ramp (decel > 0) or with the power stage off (decel 0: the
// demand drops at once, the wheel coasts).
void FakeCia402Drives::start_stop(Drive& d, std::uint32_t decel) noexcept {
  d.stopping = decel > 0 && d.demand_velocity != 0;
  d.stop_decel = decel;
  if (!d.stopping) d.demand_velocity = 0;
}

// Quick stop from operation enabled, as 0x605A says.
void FakeCia402Drives::quick_stop(Drive& d) noexcept {
  const int o = d.quick_stop_option;
  if (o == 0) {  // disable drive function
    d.state = DriveState::kSwitchOnDisabled;
    start_stop(d, 0);
    return;
  }
  d.state = DriveState::kQuickStop;
  start_stop(d, o == 1 || o == 5 ? d.profile_decel : d.quick_stop_decel);
}

// The demand follows the target while enabled and ramps to 0 on a stop;
// quick stop codes 1-4 leave quick stop active for switch on disabled when
// the ramp is done (5-8 stay).
void FakeCia402Drives::ramp(Drive& d, double dt_s) noexcept {
  if (d.state == DriveState::kFault || d.state == DriveState::kSwitchOnDisabled) {
    d.stopping = false;  // the power stage is off
  }
  if (!d.stopping) {
    d.demand_velocity = d.state == DriveState::kOperationEnabled ? d.target_velocity : 0;
    return;
  }
  const double step = static_cast<double>(d.stop_decel) * dt_s;
  const double v = static_cast<double>(d.demand_velocity);
  const double next = v > 0 ? std::max(0.0, v - step) : std::min(0.0, v + step);
  d.demand_velocity = static_cast<std::int32_t>(next);
  if (d.demand_velocity != 0) return;
  d.stopping = false;
  if (d.state == DriveState::kQuickStop && d.quick_stop_option >= 1 && d.quick_stop_option <= 4) {
    d.state = DriveState::kSwitchOnDisabled;
  }
}

void FakeCia402Drives::controlword(Drive& d, std::uint16_t cw) noexcept {
  const std::uint16_t prev = d.last_controlword;
  d.last_controlword = cw;
  if (d.state == DriveState::kFault) {
    if ((cw & 0x80) && !(prev & 0x80)) {  // rising edge
      d.state = DriveState::kSwitchOnDisabled;
      send_emergency(d, 0);  // error reset
    }
    return;
  }
  const bool was_enabled = d.state == DriveState::kOperationEnabled;
  const std::uint16_t c = cw & 0x0F;
  if ((cw & 0x02) == 0) {  // disable voltage: the power stage is off
    d.state = DriveState::kSwitchOnDisabled;
    start_stop(d, 0);
  } else if (d.state == DriveState::kQuickStop) {
    // Quick stop active is left only through disable voltage (above).
  } else if ((cw & 0x06) == 0x02) {  // quick stop command
    if (was_enabled) {
      quick_stop(d);
    } else {
      d.state = DriveState::kSwitchOnDisabled;
    }
  } else if (c == 0x06) {
    d.state = DriveState::kReadyToSwitchOn;
    if (was_enabled) start_stop(d, d.shutdown_option == 1 ? d.profile_decel : 0);  // 0x605B
  } else if (c == 0x07) {
    if (d.state == DriveState::kReadyToSwitchOn || was_enabled) {
      d.state = DriveState::kSwitchedOn;
    }
    if (was_enabled) start_stop(d, 0);  // disable operation: power stage stays, no torque
  } else if (c == 0x0F) {
    if (d.state == DriveState::kSwitchedOn) d.state = DriveState::kOperationEnabled;
  }
  if (d.state != DriveState::kOperationEnabled) d.target_velocity = 0;
  if (d.state == DriveState::kOperationEnabled) d.stopping = false;
}

void FakeCia402Drives::handle(const CanFrame& f, double now_s) noexcept {
  const std::uint32_t id = frame_id(f);
  if (id == cia402::kNmtId && f.can_dlc >= 2) {
    for (Drive& d : drives_) {
      if (f.data[1] == 0 || f.data[1] == d.id) {
        if (f.data[0] == cia402::kNmtStart) d.nmt_operational = true;
        if (f.data[0] == 0x80) d.nmt_operational = false;  // enter pre-operational
      }
    }
    return;
  }
  for (Drive& d : drives_) {
    const std::uint32_t producer = (d.consumer_entry >> 16) & 0xFF;
    if (producer != 0 && id == cia402::kHeartbeatBase + producer && f.can_dlc >= 1) {
      d.last_master_beat_s = now_s;
      d.master_lost = false;
      continue;  // every drive consumes it
    }
    if (id == cia402::kRpdo1Base + d.id && f.can_dlc >= 6) {
      if (!d.nmt_operational) return;  // PDOs only in NMT operational
      controlword(d, static_cast<std::uint16_t>(get_le(f.data, 2)));
      if (d.state == DriveState::kOperationEnabled) {
        d.target_velocity = static_cast<std::int32_t>(get_le(f.data + 2, 4));
        d.last_command_s = now_s;
        ++d.velocity_frames;
      }
      ramp(d, 0.0);
      send_status(d);
      return;
    }
    if (id == cia402::kSdoRxBase + d.id && f.can_dlc == 8) {
      on_sdo(d, f, now_s);
      return;
    }
  }
}

// One expedited SDO request: a download (write) or an upload (read), answered
// with its ack, the value or an abort.
void FakeCia402Drives::on_sdo(Drive& d, const CanFrame& f, double now_s) noexcept {
  const auto index = static_cast<std::uint16_t>(get_le(f.data + 1, 2));
  const std::uint8_t sub = f.data[3];
  std::uint8_t a[8] = {cia402::kSdoWriteAck, f.data[1], f.data[2], f.data[3], 0, 0, 0, 0};
  std::uint32_t abort = 0;
  if (f.data[0] == cia402::kSdoRead) {
    std::uint32_t value = 0;
    int bytes = 4;
    abort = sdo_read(d, index, sub, value, bytes);
    if (faults_.misread.hits(index, wheel_of(d)))
      value = (value + 1) & cia402::sdo_value_mask(bytes);
    a[0] = cia402::sdo_read_answer(bytes);
    put_le(a + 4, value, bytes);
  } else {
    const int bytes = 4 - ((f.data[0] >> 2) & 3);
    const std::uint32_t value = static_cast<std::uint32_t>(get_le(f.data + 4, bytes));
    abort = faults_.reject_sdo                        ? cia402::kAbortNoObject
            : faults_.refuse.hits(index, wheel_of(d)) ? cia402::kAbortValueRange
                                                      : sdo_write(d, index, sub, value, now_s);
  }
  if (abort != 0) {
    a[0] = cia402::kSdoAbort;
    put_le(a + 4, abort, 4);
  }
  if (!faults_.silent) transport_->send(make_frame(cia402::kSdoTxBase + d.id, a, 8));
  ramp(d, 0.0);
  send_status(d);
}

// Stores a written object, or says why not (SDO abort code).
std::uint32_t FakeCia402Drives::sdo_write(Drive& d, std::uint16_t index, std::uint8_t sub,
                                          std::uint32_t value, double now_s) noexcept {
  const auto i16 = static_cast<std::int16_t>(value);
  const auto in = [&](int lo, int hi) { return i16 >= lo && i16 <= hi; };
  switch (index) {
    case cia402::kProducerHeartbeatTime:
      heartbeat_period_s_ = static_cast<double>(value & 0xFFFF) * 1e-3;
      return 0;
    case cia402::kConsumerHeartbeatTime:
      if (sub != 1) return cia402::kAbortNoObject;
      d.consumer_entry = value;
      d.last_master_beat_s = -1.0;
      return 0;
    case cia402::kAbortConnectionOption:  // 0..3 (manufacturer codes < 0: none here)
      if (!in(0, 3)) return cia402::kAbortValueRange;
      d.abort_option = i16;
      return 0;
    case cia402::kQuickStopOption:  // 0..8
      if (!in(0, 8)) return cia402::kAbortValueRange;
      d.quick_stop_option = i16;
      return 0;
    case cia402::kShutdownOption:  // 0..1
      if (!in(0, 1)) return cia402::kAbortValueRange;
      d.shutdown_option = i16;
      return 0;
    case cia402::kQuickStopDecel:
    case cia402::kProfileDecel:  // 0 would never stop
      if (value == 0) return cia402::kAbortValueRange;
      (index == cia402::kQuickStopDecel ? d.quick_stop_decel : d.profile_decel) = value;
      return 0;
    case cia402::kModesOfOperation:
      d.mode = static_cast<std::int8_t>(value);
      return 0;
    case cia402::kControlword:
      controlword(d, static_cast<std::uint16_t>(value));
      return 0;
    case cia402::kTargetVelocity:
      if (d.state == DriveState::kOperationEnabled) {
        d.target_velocity = static_cast<std::int32_t>(value);
        d.last_command_s = now_s;
        ++d.velocity_frames;
      }
      return 0;
    default:
      return cia402::kAbortNoObject;
  }
}

std::uint32_t FakeCia402Drives::sdo_read(const Drive& d, std::uint16_t index, std::uint8_t sub,
                                         std::uint32_t& value, int& bytes) const noexcept {
  const auto i16 = [](int v) { return static_cast<std::uint32_t>(static_cast<std::uint16_t>(v)); };
  bytes = 2;
  switch (index) {
    case cia402::kConsumerHeartbeatTime:
      if (sub != 1) return cia402::kAbortNoObject;
      value = d.consumer_entry;
      bytes = 4;
      return 0;
    case cia402::kProducerHeartbeatTime:
      value = static_cast<std::uint32_t>(std::lround(heartbeat_period_s_ * 1e3));
      return 0;
    case cia402::kAbortConnectionOption:
      value = i16(d.abort_option);
      return 0;
    case cia402::kQuickStopOption:
      value = i16(d.quick_stop_option);
      return 0;
    case cia402::kShutdownOption:
      value = i16(d.shutdown_option);
      return 0;
    case cia402::kQuickStopDecel:
    case cia402::kProfileDecel:
      value = index == cia402::kQuickStopDecel ? d.quick_stop_decel : d.profile_decel;
      bytes = 4;
      return 0;
    case cia402::kModesOfOperation:
      value = static_cast<std::uint8_t>(d.mode);
      bytes = 1;
      return 0;
    case cia402::kStatusword:
      value = cia402::statusword_of(d.state);
      return 0;
    default:
      return cia402::kAbortNoObject;
  }
}

void FakeCia402Drives::step(double now_s) noexcept {
  const double dt_s = last_step_s_ >= 0.0 ? std::max(0.0, now_s - last_step_s_) : 0.0;
  last_step_s_ = now_s;
  CanFrame f;
  while (transport_->receive(f) == CanIo::kOk) {
    ++received_;
    if (faults_.drop_every > 0 && received_ % static_cast<std::uint64_t>(faults_.drop_every) == 0) {
      ++dropped_;
      continue;
    }
    handle(f, now_s);
  }
  for (Drive& d : drives_) {
    watch_master(d, now_s);
    ramp(d, dt_s);
    // The drive's own watchdog: no velocity for command_timeout_s -> stop.
    if (d.state == DriveState::kOperationEnabled && d.last_command_s >= 0 &&
        now_s - d.last_command_s > params_.command_timeout_s && d.target_velocity != 0) {
      d.target_velocity = 0;
      start_stop(d, d.quick_stop_decel);  // enabled, on the quick stop ramp
      ++watchdog_stops_;
    }
  }
  if (faults_.silent) return;
  // Until the host sets 0x1017 the drive beats at its factory 100 ms.
  const double hb_period = heartbeat_period_s_ > 0 ? heartbeat_period_s_ : 0.1;
  if (now_s - last_heartbeat_s_ >= hb_period) {
    last_heartbeat_s_ = now_s;
    for (Drive& d : drives_) {
      const std::uint8_t s = d.boot_pending ? 0x00 : (d.nmt_operational ? 0x05 : 0x7F);
      d.boot_pending = false;
      transport_->send(make_frame(cia402::kHeartbeatBase + d.id, &s, 1));
    }
  }
  if (now_s - last_tpdo_s_ >= 0.05) {
    last_tpdo_s_ = now_s;
    for (const Drive& d : drives_) {
      if (d.nmt_operational) send_status(d);
    }
  }
}

void FakeCia402Drives::inject_fault(int wheel, std::uint16_t error_code) noexcept {
  Drive& d = drives_[static_cast<std::size_t>(wheel)];
  d.state = DriveState::kFault;
  d.target_velocity = 0;
  start_stop(d, 0);
  send_emergency(d, error_code);
  send_status(d);
}

void FakeCia402Drives::reboot(int wheel) noexcept {
  Drive& d = drives_[wheel];
  d = Drive{d.id};
  d.boot_pending = true;
  last_heartbeat_s_ = -1e9;  // boot-up message on the next step
}

void FakeCia402Drives::set_velocity_actual(int wheel, std::int32_t counts) noexcept {
  Drive& d = drives_[static_cast<std::size_t>(wheel)];
  d.measured = true;
  d.velocity_actual = counts;
}

void FakeCia402Drives::send_error_frame(bool bus_off) noexcept {
  CanFrame f{};
  f.can_id = CAN_ERR_FLAG | (bus_off ? CAN_ERR_BUSOFF : CAN_ERR_CRTL);
  f.can_dlc = 8;
  transport_->send(f);
}

FakeSignalController::FakeSignalController(const CanParams& params, std::unique_ptr<CanTransport> t)
    : params_(params), transport_(std::move(t)) {}

void FakeSignalController::step(double /*now_s*/) noexcept {
  CanFrame f;
  while (transport_->receive(f) == CanIo::kOk) {
    ++received_;
    if (faults_.drop_every > 0 && received_ % static_cast<std::uint64_t>(faults_.drop_every) == 0) {
      continue;
    }
    const std::uint32_t id = frame_id(f);
    const bool ext = (f.can_id & CAN_EFF_FLAG) != 0;
    bool used = false;
    if (id == static_cast<std::uint32_t>(params_.left_signal.can_id) &&
        ext == params_.left_signal.extended) {
      left_ =
          signal_physical_from_raw(params_.left_signal, unpack_signal(params_.left_signal, f.data));
      used = true;
    }
    if (id == static_cast<std::uint32_t>(params_.right_signal.can_id) &&
        ext == params_.right_signal.extended) {
      right_ = signal_physical_from_raw(params_.right_signal,
                                        unpack_signal(params_.right_signal, f.data));
      used = true;
    }
    frames_ += used;
  }
}

void FakeSignalController::send_error_frame(bool bus_off) noexcept {
  CanFrame f{};
  f.can_id = CAN_ERR_FLAG | (bus_off ? CAN_ERR_BUSOFF : CAN_ERR_CRTL);
  f.can_dlc = 8;
  transport_->send(f);
}

}  // namespace ramp::hal
