// The CDR bytes of a DDS sample as Cyclone DDS puts them on the wire for
// these (final, XCDR1) types and as rosbag2 stores them: the 4-byte
// encapsulation header CDR_LE (00 01 00 00), then the sample written by
// Cyclone's own serialiser (dds_stream_writeLE) from the idlc type's
// marshalling ops. One buffer, reused: the bytes stay valid until the next
// call.
#pragma once

#include <dds/dds.h>

#include <cstdint>
#include <memory>
#include <vector>

namespace ramp::app::record {

class CdrSerializer {
 public:
  CdrSerializer();
  ~CdrSerializer();
  CdrSerializer(const CdrSerializer&) = delete;
  CdrSerializer& operator=(const CdrSerializer&) = delete;

  // The sample's bytes, header included.
  const std::vector<std::uint8_t>& serialize(const dds_topic_descriptor_t* type,
                                             const void* sample);

 private:
  struct Stream;
  std::unique_ptr<Stream> stream_;
  std::vector<std::uint8_t> bytes_;
};

}  // namespace ramp::app::record
