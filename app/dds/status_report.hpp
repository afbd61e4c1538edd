// rt/ramp/status (ramp_msgs/Status) and rt/diagnostics (one DiagnosticStatus
// per component) from the stack's counters and the latest control snapshot.
// Every counter comes from walking the counter structs' visit() descriptions;
// nothing here lists counters by hand. Telemetry thread only (allocates the
// strings it points the C messages at; it owns them until the next build).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "app/dds/telemetry_sources.hpp"
#include "diagnostic_msgs.h"
#include "ramp_msgs.h"

namespace ramp::app::dds {

struct CounterEntry {
  std::string name;  // component.counter
  std::string unit;
  std::uint64_t value = 0;
};

// Every counter of the stack, in a fixed order.
std::vector<CounterEntry> collect_counters(const Stack& stack, const TelemetryCounters& t);

// 0 ok, 1 degraded, 2 stopping, 3 stopped.
[[nodiscard]] std::uint8_t health_of(DriveState s, double left_mps, double right_mps) noexcept;

class StatusReport {
 public:
  // Whether ramp's participant runs DDS Security (security_mode_name()):
  // the status's "dds.security" parameter and the diagnostics' dds message.
  void set_security(std::string_view mode) { security_ = mode; }
  // Fills `msg` (strings and sequences point into this object), its header
  // stamped `stamp` (the cycle's, in the data clock).
  void build_status(const Stack& stack, const TelemetryCounters& t, const ControlSnapshot& snap,
                    builtin_interfaces_msg_dds__Time_ stamp, ramp_msgs_msg_dds__Status_& msg);
  void build_diagnostics(const Stack& stack, const TelemetryCounters& t,
                         const ControlSnapshot& snap, builtin_interfaces_msg_dds__Time_ stamp,
                         diagnostic_msgs_msg_dds__DiagnosticArray_& msg);

 private:
  struct Component {
    std::uint8_t level = 0;
    std::string name, message;
    std::vector<std::pair<std::string, std::string>> values;
  };
  std::string frame_, state_, rejection_, pipeline_;
  std::vector<CounterEntry> counters_;
  std::vector<std::string> stage_names_;
  std::vector<ramp_msgs_msg_dds__StageTiming_> stages_;
  std::vector<ramp_msgs_msg_dds__Counter_> counter_msgs_;
  std::vector<std::pair<std::string, std::string>> params_;
  std::vector<diagnostic_msgs_msg_dds__KeyValue_> param_msgs_;
  std::vector<Component> components_;
  std::vector<std::vector<diagnostic_msgs_msg_dds__KeyValue_>> component_values_;
  std::vector<diagnostic_msgs_msg_dds__DiagnosticStatus_> statuses_;
  std::string hardware_id_ = "ramp";
  std::string security_ = "off";
};

}  // namespace ramp::app::dds
