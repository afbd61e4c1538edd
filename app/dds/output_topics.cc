#include "app/dds/output_topics.hpp"

#include "app/dds/dds_entities.hpp"

namespace ramp::app::dds {

const OutputTopic& output_topic(Output id) noexcept {
  return kOutputTopics[static_cast<std::size_t>(id)];
}

std::string output_topic_name(const DdsParams& d, const OutputTopic& t) {
  return t.setting != nullptr ? d.*t.setting : join_topic(d.topic_prefix, t.name);
}

}  // namespace ramp::app::dds
