#include "ramp/hal/can/fake_motor_controller.hpp"

#include <linux/can/error.h>

#include "ramp/hal/can/can_signal_codec.hpp"

namespace ramp::hal {

using cia402::DriveState;

FakeCia402Drives::FakeCia402Drives(const CanParams& params, std::unique_ptr<CanTransport> t)
    : params_(params), transport_(std::move(t)) {
  drives_[0].id = static_cast<std::uint8_t>(params.left_node_id);
  drives_[1].id = static_cast<std::uint8_t>(params.right_node_id);
}

std::int32_t FakeCia402Drives::actual_of(const Drive& d) noexcept {
  return d.measured ? d.velocity_actual : d.target_velocity;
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

// Velocity actual value 0x606C: the owner's measurement, else the target
// (a drive that follows its target at once).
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
      if (d.state == DriveState::kOperationEnabled) d.state = DriveState::kQuickStop;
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
  const std::uint16_t c = cw & 0x0F;
  if ((cw & 0x02) == 0) {  // disable voltage
    d.state = DriveState::kSwitchOnDisabled;
  } else if (d.state == DriveState::kQuickStop) {
    // Quick stop active is left only through disable voltage (above).
  } else if (c == 0x06) {
    d.state = DriveState::kReadyToSwitchOn;
  } else if (c == 0x07) {
    if (d.state == DriveState::kReadyToSwitchOn || d.state == DriveState::kOperationEnabled) {
      d.state = DriveState::kSwitchedOn;
    }
  } else if (c == 0x0F) {
    if (d.state == DriveState::kSwitchedOn) d.state = DriveState::kOperationEnabled;
  }
  if (d.state != DriveState::kOperationEnabled) d.target_velocity = 0;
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
      send_status(d);
      return;
    }
    if (id == cia402::kSdoRxBase + d.id && f.can_dlc == 8) {
      const std::uint16_t index = static_cast<std::uint16_t>(get_le(f.data + 1, 2));
      std::uint8_t a[8] = {cia402::kSdoWriteAck, f.data[1], f.data[2], f.data[3], 0, 0, 0, 0};
      bool ok = !faults_.reject_sdo;
      if (ok && index == cia402::kProducerHeartbeatTime) {
        heartbeat_period_s_ = static_cast<double>(get_le(f.data + 4, 2)) * 1e-3;
      } else if (ok && index == cia402::kConsumerHeartbeatTime && f.data[3] == 1) {
        d.consumer_entry = static_cast<std::uint32_t>(get_le(f.data + 4, 4));
        d.last_master_beat_s = -1.0;
      } else if (ok && index == cia402::kAbortConnectionOption) {
        d.abort_option = static_cast<std::int16_t>(get_le(f.data + 4, 2));
      } else if (ok && index == cia402::kModesOfOperation) {
        d.mode = f.data[4];
      } else if (ok && index == cia402::kControlword) {
        controlword(d, static_cast<std::uint16_t>(get_le(f.data + 4, 2)));
      } else if (ok && index == cia402::kTargetVelocity) {
        if (d.state == DriveState::kOperationEnabled) {
          d.target_velocity = static_cast<std::int32_t>(get_le(f.data + 4, 4));
          d.last_command_s = now_s;
          ++d.velocity_frames;
        }
      } else if (ok) {
        ok = false;
      }
      if (!ok) {
        a[0] = cia402::kSdoAbort;
        put_le(a + 4, 0x06020000u, 4);  // object does not exist
      }
      if (!faults_.silent) transport_->send(make_frame(cia402::kSdoTxBase + d.id, a, 8));
      send_status(d);
      return;
    }
  }
}

void FakeCia402Drives::step(double now_s) noexcept {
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
    // The drive's own watchdog: no velocity for command_timeout_s -> stop.
    if (d.state == DriveState::kOperationEnabled && d.last_command_s >= 0 &&
        now_s - d.last_command_s > params_.command_timeout_s && d.target_velocity != 0) {
      d.target_velocity = 0;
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
