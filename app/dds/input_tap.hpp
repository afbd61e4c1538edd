// The accepted inputs on their way to the recording: the DDS input thread
// serialises each sample the InputGate accepted into a slot of a ring that
// the telemetry thread (the recorder's owner) drains. The table below is the
// one place that lists the recorded inputs: a new input is a line here and
// one offer() where its sample is accepted (dds_inputs.cc).
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "app/config/runtime_params.hpp"
#include "app/record/cdr.hpp"
#include "app/record/record_counters.hpp"
#include "geometry_msgs.h"
#include "nav_msgs.h"
#include "ramp/rt/channel.hpp"

namespace ramp::app::dds {

enum class RecordedInput : std::uint8_t { kOdometry, kGoal };

struct RecordedInputTopic {
  RecordedInput input;
  const dds_topic_descriptor_t* type;
  std::string DdsParams::*topic;  // its ROS 2 name in the settings
};
inline const RecordedInputTopic kRecordedInputs[] = {
    {RecordedInput::kOdometry, &nav_msgs_msg_dds__Odometry__desc, &DdsParams::odom_topic},
    {RecordedInput::kGoal, &geometry_msgs_msg_dds__PoseStamped__desc, &DdsParams::goal_topic},
};

// One accepted sample as CDR (odometry, the largest, is about 700 bytes).
struct InputSample {
  RecordedInput input = RecordedInput::kOdometry;
  double stamp_s = 0.0;  // its header stamp
  std::uint32_t size = 0;
  std::array<std::uint8_t, 2048> cdr{};
};
inline constexpr std::size_t kInputRingSize = 256;  // > 1 s of odometry at 100 Hz plus slack

// The input thread's end; an unconnected tap (no recording) does nothing.
class InputTap {
 public:
  InputTap() = default;
  InputTap(rt::RingWriter<InputSample> ring, record::RecordCounters& counters)
      : ring_(std::move(ring)), counters_(&counters) {}

  void offer(RecordedInput input, const void* sample, double stamp_s) noexcept;

 private:
  rt::RingWriter<InputSample> ring_;
  record::RecordCounters* counters_ = nullptr;
  record::CdrSerializer cdr_;
  InputSample slot_;
};

}  // namespace ramp::app::dds
