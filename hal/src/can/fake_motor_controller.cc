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

void FakeCia402Drives::send_status(const Drive& d) noexcept {
  if (faults_.silent) return;
  std::uint8_t b[2];
  put_le(b, cia402::statusword_of(d.state), 2);
  transport_->send(make_frame(cia402::kTpdo1Base + d.id, b, 2));
}

void FakeCia402Drives::controlword(Drive& d, std::uint16_t cw) noexcept {
  const std::uint16_t prev = d.last_controlword;
  d.last_controlword = cw;
  if (d.state == DriveState::kFault) {
    if ((cw & 0x80) && !(prev & 0x80)) d.state = DriveState::kSwitchOnDisabled;  // rising edge
    return;
  }
  const std::uint16_t c = cw & 0x0F;
  if ((cw & 0x02) == 0) {  // disable voltage
    d.state = DriveState::kSwitchOnDisabled;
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

void FakeCia402Drives::inject_fault(int wheel) noexcept {
  drives_[wheel].state = DriveState::kFault;
  drives_[wheel].target_velocity = 0;
  send_status(drives_[wheel]);
}

void FakeCia402Drives::reboot(int wheel) noexcept {
  Drive& d = drives_[wheel];
  d = Drive{d.id};
  d.boot_pending = true;
  last_heartbeat_s_ = -1e9;  // boot-up message on the next step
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
