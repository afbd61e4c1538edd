// What ramp tells each CiA 402 drive at every bring-up (after a reboot too:
// a drive forgets what it was told), and the check that the drive took it.
// Each object is written by expedited SDO download; those that decide how the
// drive stops by itself are then read back (upload) and compared:
//
//   object                        name (can.optional_objects)  on abort / other value
//   0x1017    producer heartbeat  -                             skipped (a drive may beat anyway)
//   0x1016.1  consumer heartbeat  consumer_heartbeat            drive not enabled
//   0x6007    abort connection    abort_connection              drive not enabled
//   0x605A    quick stop option   quick_stop_option             drive not enabled
//   0x605B    shutdown option     shutdown_option               drive not enabled
//   0x6085    quick stop decel.   quick_stop_decel              drive not enabled
//   0x6060    mode of operation   -                             asked again after state_retry_s
//
// An object named in can.optional_objects is tolerated instead (counted).
// A drive not enabled keeps its fault (a CommissioningFault naming the object)
// until it reboots or its heartbeat is lost, when the bring-up starts again.
//
// The driver asks next() what to send and hands every SDO answer to
// on_answer(); both are noexcept and allocation-free (control thread).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "ramp/core/param_schema.hpp"
#include "ramp/hal/can/can_counters.hpp"
#include "ramp/hal/can/can_params.hpp"
#include "ramp/hal/can/cia402_feedback.hpp"
#include "ramp/hal/can/wheel_feedback.hpp"

namespace ramp::hal {

// The read-back objects, by the names can.optional_objects takes.
enum class CheckedObject : std::uint8_t {
  kConsumerHeartbeat,
  kAbortConnection,
  kQuickStopOption,
  kShutdownOption,
  kQuickStopDecel
};
inline constexpr core::ChoiceNames<CheckedObject, 5> kCheckedObjectNames{
    {{"consumer_heartbeat", CheckedObject::kConsumerHeartbeat},
     {"abort_connection", CheckedObject::kAbortConnection},
     {"quick_stop_option", CheckedObject::kQuickStopOption},
     {"shutdown_option", CheckedObject::kShutdownOption},
     {"quick_stop_decel", CheckedObject::kQuickStopDecel}}};

// "can.optional_objects: found 'x', allowed: one of ..." for each unknown or
// repeated name (configuration time).
void check_optional_objects(const std::vector<std::string>& names,
                            std::vector<std::string>& problems);

// 0x6085 in the drive's units: velocity units (counts_per_mps per wheel m/s)
// per second, at least 1.
std::uint32_t quick_stop_decel_counts(const CanParams& p) noexcept;

// The name of a commissioned object ("quick_stop_decel", "mode_of_operation").
const char* commissioned_object_name(std::uint16_t index) noexcept;

class Cia402Commissioning {
 public:
  enum class Next : std::uint8_t { kSend, kWait, kDone, kFailed };

  // Throws std::invalid_argument for unknown names in can.optional_objects.
  Cia402Commissioning(const CanParams& p, WheelCounters& counters);

  void restart(int wheel) noexcept;
  // kSend: send `out` (a download or an upload request) and wait for its
  // answer; kWait: nothing now (a retry is due later); kDone: commissioned;
  // kFailed: not to be enabled (failure()).
  Next next(int wheel, double now_s, wire::Sdo& out) noexcept;
  // An SDO answer (ack, upload answer or abort) to the request last sent.
  void on_answer(int wheel, const wire::Sdo& answer, double now_s) noexcept;
  [[nodiscard]] const CommissioningFault& failure(int wheel) const noexcept {
    return nodes_[static_cast<std::size_t>(wheel)].fault;
  }

 private:
  enum class OnAbort : std::uint8_t { kSkip, kRetry, kCheck };
  struct Step {
    std::uint16_t index;
    std::uint8_t sub;
    std::uint32_t value;
    int bytes;
    OnAbort on_abort;
    bool optional;  // kCheck only: named in can.optional_objects
  };
  struct NodeProgress {
    int step = 0;
    bool reading = false;  // the write was taken: the read-back is next
    double retry_after_s = 0.0;
    CommissioningFault fault;
  };
  void add(std::uint16_t index, std::uint8_t sub, std::uint32_t value, int bytes, OnAbort on_abort,
           bool optional = false) noexcept;
  void on_abort(NodeProgress& n, const Step& s, std::uint32_t code, double now_s) noexcept;
  void on_read(NodeProgress& n, const Step& s, const wire::Sdo& a) noexcept;
  void fail(NodeProgress& n, const Step& s, const CommissioningFault& f) noexcept;
  void advance(NodeProgress& n) noexcept;

  WheelCounters& counters_;
  double retry_s_;
  std::array<Step, 7> steps_{};
  int step_count_ = 0;
  std::array<NodeProgress, 2> nodes_;
};

}  // namespace ramp::hal
