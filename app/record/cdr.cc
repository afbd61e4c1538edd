#include "app/record/cdr.hpp"

#include <dds/ddsi/ddsi_cdrstream.h>

namespace ramp::app::record {
namespace {

constexpr std::uint8_t kCdrLe[4] = {0x00, 0x01, 0x00, 0x00};
constexpr std::uint32_t kXcdr1 = 1;  // CDR_ENC_VERSION_1

}  // namespace

struct CdrSerializer::Stream {
  dds_ostreamLE_t os{};
  Stream() { dds_ostreamLE_init(&os, 4096, kXcdr1); }
  ~Stream() { dds_ostreamLE_fini(&os); }
};

CdrSerializer::CdrSerializer() : stream_(std::make_unique<Stream>()) {}
CdrSerializer::~CdrSerializer() = default;

const std::vector<std::uint8_t>& CdrSerializer::serialize(const dds_topic_descriptor_t* type,
                                                          const void* sample) {
  // Alignment counts from the first byte after the header: the stream starts
  // at 0 each time, keeping the buffer it grew to.
  dds_ostreamLE_t& os = stream_->os;
  os.x.m_index = 0;
  dds_stream_writeLE(&os, static_cast<const char*>(sample), type->m_ops);
  bytes_.assign(std::begin(kCdrLe), std::end(kCdrLe));
  bytes_.insert(bytes_.end(), os.x.m_buffer, os.x.m_buffer + os.x.m_index);
  return bytes_;
}

}  // namespace ramp::app::record
