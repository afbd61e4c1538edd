#include "app/dds/dds_node.hpp"

#include <cstdlib>

namespace ramp::app::dds {
namespace {

std::string env_uri() {
  const char* v = std::getenv("CYCLONEDDS_URI");
  return v == nullptr ? std::string() : std::string(v);
}

}  // namespace

DdsNode::DdsNode(Stack& stack)
    : participant_(stack.settings().dds.domain_id, env_uri(), stack.settings().dds.config_uri,
                   stack.settings().dds.security, stack.settings().dds.require_security),
      telemetry_(participant_, stack, stack.take_telemetry_ports()),
      inputs_(participant_, stack.settings(), stack.input_gate(),
              telemetry_.counters().inputs_invalid) {}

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
