#include "app/dds/dds_node.hpp"

#include <cstdlib>

namespace ramp::app::dds {
namespace {

rt::RingEnds<InputSample> input_ring(const Settings& s) {
  if (s.record.path.empty()) return {};
  return rt::make_ring<InputSample>(kInputRingSize);
}

}  // namespace

std::string cyclone_env_uri() {
  const char* v = std::getenv("CYCLONEDDS_URI");
  return v == nullptr ? std::string() : std::string(v);
}

DdsNode::DdsNode(Stack& stack)
    : participant_(stack.settings().dds.domain_id, cyclone_env_uri(),
                   stack.settings().dds.config_uri, stack.settings().dds.security,
                   stack.settings().dds.require_security),
      input_ring_(input_ring(stack.settings())),
      telemetry_(participant_, stack, stack.take_telemetry_ports(), std::move(input_ring_.reader)),
      tap_(std::move(input_ring_.writer), telemetry_.counters().record),
      inputs_(participant_, stack.settings(), stack.input_gate(),
              telemetry_.counters().inputs_invalid, &tap_) {}

DdsNode::~DdsNode() { stop(); }

void DdsNode::start() {
  inputs_.start();
  telemetry_.start();
}

void DdsNode::stop() noexcept {
  inputs_.stop();
  telemetry_.stop();
}

}  // namespace ramp::app::dds
