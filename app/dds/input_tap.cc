#include "app/dds/input_tap.hpp"

#include <cstring>

namespace ramp::app::dds {

void InputTap::offer(RecordedInput input, const void* sample, double stamp_s) noexcept {
  if (!ring_.connected()) return;
  const dds_topic_descriptor_t* type = nullptr;
  for (const RecordedInputTopic& t : kRecordedInputs) {
    if (t.input == input) type = t.type;
  }
  if (type == nullptr) {  // an input missing from kRecordedInputs
    ++counters_->inputs_dropped;
    return;
  }
  try {
    const auto& bytes = cdr_.serialize(type, sample);
    if (bytes.size() > slot_.cdr.size()) {
      ++counters_->inputs_dropped;
      return;
    }
    slot_.input = input;
    slot_.stamp_s = stamp_s;
    slot_.size = static_cast<std::uint32_t>(bytes.size());
    std::memcpy(slot_.cdr.data(), bytes.data(), bytes.size());
    if (!ring_.try_push(slot_)) ++counters_->inputs_dropped;
  } catch (...) {  // out of memory while the serialiser's buffer grew
    ++counters_->inputs_dropped;
  }
}

}  // namespace ramp::app::dds
