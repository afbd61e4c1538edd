#include "ramp/hal/can/signal_driver.hpp"

#include <stdexcept>

#include "ramp/hal/can/can_signal_codec.hpp"

namespace ramp::hal {

SignalWheelDriver::SignalWheelDriver(const CanParams& params,
                                     std::unique_ptr<CanTransport> transport)
    : params_(params),
      transport_(std::move(transport)),
      shared_frame_(params.left_signal.can_id == params.right_signal.can_id &&
                    params.left_signal.extended == params.right_signal.extended),
      link_(params.recovery_backoff_min_s, params.recovery_backoff_max_s) {
  if (!transport_) throw std::invalid_argument("can: no transport");
  for (const CanSignal* s : {&params.left_signal, &params.right_signal}) {
    if (!signal_fits(*s)) throw std::invalid_argument("can: a wheel signal does not fit its frame");
    if (!s->extended && s->can_id > 0x7FF) {
      throw std::invalid_argument("can: standard id above 0x7FF (set extended)");
    }
  }
  if (shared_frame_) {
    std::uint8_t a[8] = {}, b[8] = {};
    pack_signal(params.left_signal, -1, a);
    pack_signal(params.right_signal, -1, b);
    for (int i = 0; i < 8; ++i) {
      if ((a[i] & b[i]) != 0) throw std::invalid_argument("can: left and right signals overlap");
    }
  }
}

bool SignalWheelDriver::send_speeds(double left_mps, double right_mps) noexcept {
  const CanSignal* sig[2] = {&params_.left_signal, &params_.right_signal};
  const double sign[2] = {params_.invert_left ? -1.0 : 1.0, params_.invert_right ? -1.0 : 1.0};
  const double mps[2] = {left_mps, right_mps};
  std::uint8_t data[2][8] = {};
  for (int w = 0; w < 2; ++w) {
    bool clamped = false;
    const std::int64_t raw =
        signal_raw_from_physical(*sig[w], sign[w] * mps[w] * params_.counts_per_mps, clamped);
    if (clamped) ++counters_.clamped;  // the signal range is narrower than max_wheel_mps
    pack_signal(*sig[w], raw, shared_frame_ ? data[0] : data[w]);
  }
  bool ok = true;
  for (int w = 0; w < (shared_frame_ ? 1 : 2); ++w) {
    const CanFrame f = make_frame(
        static_cast<std::uint32_t>(sig[w]->can_id), data[w],
        static_cast<std::uint8_t>(shared_frame_ ? std::max(sig[0]->dlc, sig[1]->dlc) : sig[w]->dlc),
        sig[w]->extended);
    const CanIo r = transport_->send(f);
    if (r == CanIo::kClosed) closed_ = true;
    if (r != CanIo::kOk) {
      ++counters_.send_failures;
      faults_ |= kWheelFaultSendRefused;
      ok = false;
    } else {
      counters_.commands_sent += shared_frame_ ? 2 : 1;
    }
  }
  return ok;
}

void SignalWheelDriver::recover(double now_s) noexcept {
  if (!link_.down()) {
    ++counters_.link_losses;
    link_.lost(now_s);
  }
  if (!link_.retry_due(now_s)) return;
  ++counters_.link_retries;
  if (transport_->reopen()) {
    closed_ = false;
    link_.retrying();
  } else {
    link_.retry_failed(now_s);
  }
}

WheelIo SignalWheelDriver::read(double now_s, WheelFeedback& out) noexcept {
  ++counters_.cycles;
  if (closed_ || !transport_->is_open()) recover(now_s);
  CanFrame f;
  for (int i = 0; i < 256; ++i) {  // answers / status frames: not used by this protocol
    const CanIo r = transport_->receive(f);
    if (r == CanIo::kClosed) closed_ = true;
    if (r != CanIo::kOk) break;
    ++counters_.unexpected_frames;
  }
  const std::uint64_t errs = transport_->counters().error_frames.load();
  counters_.bus_errors += errs - last_bus_errors_;
  last_bus_errors_ = errs;
  const std::uint64_t bus_off = transport_->counters().bus_off.load();
  bus_fault_ = transport_->bus_off() || bus_off != last_bus_off_;
  last_bus_off_ = bus_off;
  update_phase(false);
  out = WheelFeedback{};
  out.stamp_s = now_s;
  out.phase = phase_.load(std::memory_order_relaxed);
  out.faults = static_cast<std::uint16_t>(faults_ | (bus_fault_ ? kWheelFaultBusOff : 0));
  faults_ = kWheelFaultNone;
  return io();
}

WheelIo SignalWheelDriver::write(double left_mps, double right_mps, double now_s,
                                 WheelStatus& st) noexcept {
  (void)now_s;
  st = WheelStatus{};
  st.left_sent_mps = sanitize_wheel_command(left_mps, params_.max_wheel_mps, counters_);
  st.right_sent_mps = sanitize_wheel_command(right_mps, params_.max_wheel_mps, counters_);
  st.sent = !closed_ && send_speeds(st.left_sent_mps, st.right_sent_mps);
  if (!st.sent) st.left_sent_mps = st.right_sent_mps = 0.0;
  if (st.sent) link_.up();
  update_phase(st.sent);
  return io();
}

// No handshake: operational once a command went out, until the link fails.
void SignalWheelDriver::update_phase(bool sent) noexcept {
  const WheelPhase p = phase_.load(std::memory_order_relaxed);
  const WheelPhase next = closed_ || link_.down()                 ? WheelPhase::kRecovering
                          : bus_fault_                            ? WheelPhase::kFault
                          : sent || p == WheelPhase::kOperational ? WheelPhase::kOperational
                                                                  : WheelPhase::kBringUp;
  phase_.store(next, std::memory_order_relaxed);
}

WheelIo SignalWheelDriver::io() const noexcept {
  const WheelPhase p = phase_.load(std::memory_order_relaxed);
  return p == WheelPhase::kRecovering ? WheelIo::kDeactivate
         : p == WheelPhase::kFault    ? WheelIo::kError
                                      : WheelIo::kOk;
}

void SignalWheelDriver::deactivate(double now_s) noexcept {
  (void)now_s;
  if (!closed_) send_speeds(0.0, 0.0);
}

}  // namespace ramp::hal
