// The recording of ramp's topics: each DDS topic (an idlc type and its ROS 2
// name) becomes an MCAP channel with its ROS 2 message definition (ros2msg,
// profile ros2, message encoding cdr, as rosbag2 writes them), each sample
// the CDR bytes Cyclone sends for it. Owned and called by the telemetry
// thread only; every write is noexcept and counts what fails.
#pragma once

#include <dds/dds.h>

#include <cstdint>
#include <string>

#include "app/record/cdr.hpp"
#include "app/record/mcap_file.hpp"
#include "app/record/record_counters.hpp"
#include "app/record/record_params.hpp"

namespace ramp::app::record {

class Recorder {
 public:
  // Configuration time: opens the first file (a failure is counted, not
  // thrown: the next write tries again after a back-off).
  Recorder(const RecordParams& params, RecordCounters& counters);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // Configuration time: a channel for DDS topic `ros_name` (e.g. "ramp/map")
  // of `type`; throws std::invalid_argument for a type without a definition.
  std::uint16_t add_topic(const dds_topic_descriptor_t* type, const std::string& ros_name);

  // stamp_s: the message's time in the data's clock (its header stamp), the
  // MCAP log and publish time; <= 0: the system clock.
  void write_sample(std::uint16_t channel, const dds_topic_descriptor_t* type, const void* sample,
                    double stamp_s, std::int64_t now_ns) noexcept;
  void write_cdr(std::uint16_t channel, const std::uint8_t* cdr, std::size_t n, double stamp_s,
                 std::int64_t now_ns) noexcept;
  // Completes the open file; idempotent.
  void close() noexcept;

 private:
  RecordCounters& counters_;
  McapFileSet files_;
  CdrSerializer cdr_;
};

}  // namespace ramp::app::record
