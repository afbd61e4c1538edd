#include "app/record/recorder.hpp"

#include <cmath>
#include <ctime>

#include "app/record/ros2msg.hpp"

namespace ramp::app::record {
namespace {

std::uint64_t log_time_ns(double stamp_s) noexcept {
  if (stamp_s > 0.0 && std::isfinite(stamp_s)) return static_cast<std::uint64_t>(stamp_s * 1e9);
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000'000u +
         static_cast<std::uint64_t>(ts.tv_nsec);
}

FileSetOptions file_options(const RecordParams& p) {
  FileSetOptions o;
  o.path = p.path;
  o.max_file_bytes = static_cast<std::uint64_t>(p.max_file_mb * 1e6);
  o.writer.profile = "ros2";
  o.writer.library = std::string("ramp ") + RAMP_VERSION;
  o.writer.chunk_bytes = static_cast<std::size_t>(p.chunk_kb) * 1024;
  o.writer.zstd_level = p.zstd_level;
  return o;
}

}  // namespace

Recorder::Recorder(const RecordParams& params, RecordCounters& counters)
    : counters_(counters), files_(file_options(params), counters) {}

Recorder::~Recorder() { close(); }

std::uint16_t Recorder::add_topic(const dds_topic_descriptor_t* type, const std::string& ros_name) {
  const std::string ros_type = ros_type_name(type->m_typename);
  return files_.add_channel("/" + ros_name, ros_type, ros2msg_definition(ros_type));
}

void Recorder::write_sample(std::uint16_t channel, const dds_topic_descriptor_t* type,
                            const void* sample, double stamp_s, std::int64_t now_ns) noexcept {
  try {
    const auto& bytes = cdr_.serialize(type, sample);
    files_.write(channel, log_time_ns(stamp_s), bytes.data(), bytes.size(), now_ns);
  } catch (...) {  // out of memory while a buffer grew
    ++counters_.write_failures;
  }
}

void Recorder::write_cdr(std::uint16_t channel, const std::uint8_t* cdr, std::size_t n,
                         double stamp_s, std::int64_t now_ns) noexcept {
  try {
    files_.write(channel, log_time_ns(stamp_s), cdr, n, now_ns);
  } catch (...) {
    ++counters_.write_failures;
  }
}

void Recorder::close() noexcept {
  try {
    files_.close();
  } catch (...) {
    ++counters_.write_failures;
  }
}

}  // namespace ramp::app::record
