// ramp as a DDS node: one participant, the input thread (odometry, goals,
// cancellations) and the telemetry thread, wired to a running Stack. Made by
// `ramp run` / `ramp replay` when dds.enabled; nothing in app/runtime knows
// about DDS.
#pragma once

#include <memory>
#include <string>

#include "app/dds/dds_entities.hpp"
#include "app/dds/dds_inputs.hpp"
#include "app/dds/telemetry.hpp"

namespace ramp::app::dds {

// CYCLONEDDS_URI, or "" when unset (Participant then takes dds.config_uri).
[[nodiscard]] std::string cyclone_env_uri();

class DdsNode {
 public:
  // Configuration time (throws DdsError / std::runtime_error). The stack
  // outlives the node. The configuration: CYCLONEDDS_URI when set, else
  // dds.config_uri.
  explicit DdsNode(Stack& stack);
  ~DdsNode();
  DdsNode(const DdsNode&) = delete;
  DdsNode& operator=(const DdsNode&) = delete;

  // Before Stack::start(): inputs may arrive as soon as the stack runs.
  void start();
  // After Stack::stop() is fine too; idempotent. Completes the recording.
  void stop() noexcept;

  [[nodiscard]] const record::RecordCounters& record_counters() noexcept {
    return telemetry_.counters().record;
  }

 private:
  Participant participant_;
  // Accepted inputs to the recording (unconnected without record.path).
  rt::RingEnds<InputSample> input_ring_;
  Telemetry telemetry_;  // before inputs_: the inputs count into its counters
  InputTap tap_;
  DdsInputs inputs_;
};

}  // namespace ramp::app::dds
