#include "ramp/hal/can/cia402_commissioning.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ramp/hal/can/cia402.hpp"

namespace ramp::hal {
namespace {

std::uint32_t ms_of(double s) noexcept {
  return static_cast<std::uint32_t>(std::clamp(std::nearbyint(s * 1e3), 1.0, 65535.0));
}

std::uint32_t i16_bits(int v) noexcept {
  return static_cast<std::uint16_t>(static_cast<std::int16_t>(v));
}

bool named(const std::vector<std::string>& names, CheckedObject o) {
  const std::string_view name = core::choice_name(kCheckedObjectNames, o);
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::string allowed_names() {
  std::string all = "one of";
  for (const auto& [name, value] : kCheckedObjectNames) all += " '" + std::string(name) + "'";
  return all;
}

}  // namespace

void check_optional_objects(const std::vector<std::string>& names,
                            std::vector<std::string>& problems) {
  for (std::size_t i = 0; i < names.size(); ++i) {
    const bool known = std::any_of(kCheckedObjectNames.begin(), kCheckedObjectNames.end(),
                                   [&](const auto& entry) { return entry.first == names[i]; });
    const bool repeated = std::find(names.begin(), names.begin() + static_cast<long>(i),
                                    names[i]) != names.begin() + static_cast<long>(i);
    if (known && !repeated) continue;
    problems.push_back("can.optional_objects: found '" + names[i] +
                       "', allowed: " + (known ? std::string("each name once") : allowed_names()));
  }
}

std::uint32_t quick_stop_decel_counts(const CanParams& p) noexcept {
  const double counts = std::nearbyint(p.quick_stop_decel_mps2 * p.counts_per_mps);
  return static_cast<std::uint32_t>(std::clamp(counts, 1.0, 4294967295.0));
}

const char* commissioned_object_name(std::uint16_t index) noexcept {
  switch (index) {
    case cia402::kProducerHeartbeatTime:
      return "producer_heartbeat";
    case cia402::kConsumerHeartbeatTime:
      return "consumer_heartbeat";
    case cia402::kAbortConnectionOption:
      return "abort_connection";
    case cia402::kQuickStopOption:
      return "quick_stop_option";
    case cia402::kShutdownOption:
      return "shutdown_option";
    case cia402::kQuickStopDecel:
      return "quick_stop_decel";
    case cia402::kModesOfOperation:
      return "mode_of_operation";
    default:
      return "object";
  }
}

Cia402Commissioning::Cia402Commissioning(const CanParams& p, WheelCounters& counters)
    : counters_(counters), retry_s_(p.state_retry_s) {
  std::vector<std::string> problems;
  check_optional_objects(p.optional_objects, problems);
  if (!problems.empty()) throw std::invalid_argument(problems.front());
  const auto& opt = p.optional_objects;
  if (p.heartbeat_timeout_s > 0.0) {
    // The drive beats 4x faster than our timeout.
    add(cia402::kProducerHeartbeatTime, 0, ms_of(p.heartbeat_timeout_s / 4.0), 2, OnAbort::kSkip);
  }
  if (p.consumer_heartbeat_timeout_s > 0.0) {
    const std::uint32_t entry = (static_cast<std::uint32_t>(p.master_node_id) << 16) |
                                ms_of(p.consumer_heartbeat_timeout_s);
    add(cia402::kConsumerHeartbeatTime, 1, entry, 4, OnAbort::kCheck,
        named(opt, CheckedObject::kConsumerHeartbeat));
  }
  if (p.abort_connection_option != AbortConnectionOption::kNone) {
    add(cia402::kAbortConnectionOption, 0, i16_bits(static_cast<int>(p.abort_connection_option)), 2,
        OnAbort::kCheck, named(opt, CheckedObject::kAbortConnection));
  }
  add(cia402::kQuickStopOption, 0, i16_bits(static_cast<int>(p.quick_stop_option)), 2,
      OnAbort::kCheck, named(opt, CheckedObject::kQuickStopOption));
  add(cia402::kShutdownOption, 0, i16_bits(static_cast<int>(p.shutdown_option)), 2, OnAbort::kCheck,
      named(opt, CheckedObject::kShutdownOption));
  add(cia402::kQuickStopDecel, 0, quick_stop_decel_counts(p), 4, OnAbort::kCheck,
      named(opt, CheckedObject::kQuickStopDecel));
  add(cia402::kModesOfOperation, 0, static_cast<std::uint32_t>(p.cia402_mode), 1, OnAbort::kRetry);
}

void Cia402Commissioning::add(std::uint16_t index, std::uint8_t sub, std::uint32_t value, int bytes,
                              OnAbort on_abort, bool optional) noexcept {
  steps_[static_cast<std::size_t>(step_count_++)] = {
      index, sub, value & cia402::sdo_value_mask(bytes), bytes, on_abort, optional};
}

void Cia402Commissioning::restart(int wheel) noexcept {
  nodes_[static_cast<std::size_t>(wheel)] = NodeProgress{};
}

Cia402Commissioning::Next Cia402Commissioning::next(int wheel, double now_s,
                                                    wire::Sdo& out) noexcept {
  const NodeProgress& n = nodes_[static_cast<std::size_t>(wheel)];
  if (n.fault.kind != CommissioningFault::Kind::kNone) return Next::kFailed;
  if (n.step >= step_count_) return Next::kDone;
  if (now_s < n.retry_after_s) return Next::kWait;
  const Step& s = steps_[static_cast<std::size_t>(n.step)];
  out = wire::Sdo{};
  out.index = s.index;
  out.sub = s.sub;
  out.command = n.reading ? cia402::kSdoRead : cia402::sdo_write_command(s.bytes);
  out.data = n.reading ? 0u : s.value;
  return Next::kSend;
}

void Cia402Commissioning::on_answer(int wheel, const wire::Sdo& a, double now_s) noexcept {
  NodeProgress& n = nodes_[static_cast<std::size_t>(wheel)];
  if (n.fault.kind != CommissioningFault::Kind::kNone || n.step >= step_count_) return;
  const Step& s = steps_[static_cast<std::size_t>(n.step)];
  if (a.index != s.index || a.sub != s.sub) return;
  if (a.command == cia402::kSdoAbort) {
    on_abort(n, s, a.data, now_s);
  } else if (n.reading) {
    on_read(n, s, a);
  } else if (a.command == cia402::kSdoWriteAck) {
    if (s.on_abort == OnAbort::kCheck) {
      n.reading = true;  // taken: now ask what the drive holds
    } else {
      advance(n);
    }
  }
}

void Cia402Commissioning::on_abort(NodeProgress& n, const Step& s, std::uint32_t code,
                                   double now_s) noexcept {
  switch (s.on_abort) {
    case OnAbort::kSkip:
      advance(n);
      break;
    case OnAbort::kRetry:
      n.retry_after_s = now_s + retry_s_;  // the drive said no: ask again later
      break;
    case OnAbort::kCheck: {
      CommissioningFault f;
      f.kind = CommissioningFault::Kind::kRefused;
      f.abort_code = code;
      fail(n, s, f);
      break;
    }
  }
}

void Cia402Commissioning::on_read(NodeProgress& n, const Step& s, const wire::Sdo& a) noexcept {
  if ((a.command & cia402::kSdoReadAnswerMask) != cia402::kSdoReadAnswer) return;
  CommissioningFault f;
  if ((a.command & cia402::kSdoReadExpedited) == 0) {
    f.kind = CommissioningFault::Kind::kUnreadable;  // segmented: not a value of ours
    fail(n, s, f);
    return;
  }
  const std::uint32_t read = a.data & cia402::sdo_value_mask(s.bytes);
  if (read == s.value) {
    advance(n);
    return;
  }
  f.kind = CommissioningFault::Kind::kMismatch;
  f.wrote = s.value;
  f.read = read;
  fail(n, s, f);
}

void Cia402Commissioning::fail(NodeProgress& n, const Step& s,
                               const CommissioningFault& f) noexcept {
  if (s.optional) {
    ++counters_.commissioning_tolerated;
    advance(n);
    return;
  }
  n.fault = f;
  n.fault.index = s.index;
  n.fault.sub = s.sub;
  ++counters_.commissioning_failures;
}

void Cia402Commissioning::advance(NodeProgress& n) noexcept {
  ++n.step;
  n.reading = false;
}

}  // namespace ramp::hal
