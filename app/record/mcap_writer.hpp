// An MCAP writer (https://mcap.dev/spec): magic and header, schemas and
// channels in the data section, messages in zstd-compressed chunks each
// followed by its message indexes, then the data end, a summary (schemas,
// channels, statistics, chunk indexes), its summary offsets, the footer and
// the magic again. Indexed readers seek through the summary; streaming readers
// read the data section alone. It writes bytes to a ByteSink and never opens a
// file (mcap_file does).
//
// Not thread-safe: one thread (telemetry) owns a writer. Allocates while its
// buffers grow to a chunk's size, then reuses them.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "app/record/mcap_records.hpp"

namespace ramp::app::record {

class ByteSink {
 public:
  virtual ~ByteSink() = default;
  // false: the bytes were not all written (disk full, I/O error).
  [[nodiscard]] virtual bool write(const std::uint8_t* data, std::size_t n) noexcept = 0;
};

struct WriterOptions {
  std::string profile = "ros2";
  std::string library = "ramp";
  std::size_t chunk_bytes = 1 << 20;  // uncompressed records per chunk
  int zstd_level = 3;
};

class McapWriter {
 public:
  // Writes the magic and the header at once.
  McapWriter(ByteSink& sink, WriterOptions options);
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // Ids are given in order from 1 (schema id 0 means "no schema").
  std::uint16_t add_schema(const std::string& name, const std::string& encoding,
                           const std::string& data);
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic,
                            const std::string& message_encoding);
  // Buffers the message in the open chunk; writes the chunk once it holds
  // chunk_bytes. false once any write to the sink has failed.
  bool add_message(std::uint16_t channel_id, std::uint64_t log_time_ns,
                   std::uint64_t publish_time_ns, const std::uint8_t* data, std::size_t n);
  // Writes the open chunk, the data end, the summary and the footer. Idempotent.
  bool close();

  // Bytes written to the sink plus those buffered in the open chunk.
  [[nodiscard]] std::uint64_t size_bytes() const noexcept { return offset_ + chunk_.size(); }
  [[nodiscard]] bool failed() const noexcept { return failed_; }
  [[nodiscard]] std::uint64_t message_count() const noexcept { return stats_.message_count; }

 private:
  struct ChannelState {
    Channel channel;
    std::uint64_t messages = 0;
    std::vector<std::pair<std::uint64_t, std::uint64_t>> index;  // in the open chunk
  };
  bool emit(const Bytes& bytes);
  bool flush_chunk();
  // Returns where its summary offset records begin.
  std::uint64_t put_summary(Bytes& out, std::uint64_t summary_start);

  ByteSink& sink_;
  WriterOptions options_;
  struct Zstd;
  std::unique_ptr<Zstd> zstd_;
  std::vector<Schema> schemas_;
  std::vector<ChannelState> channels_;
  std::vector<ChunkIndex> chunk_indexes_;
  Statistics stats_;
  Bytes chunk_, compressed_, staging_;  // reused
  std::uint64_t chunk_start_ns_ = 0, chunk_end_ns_ = 0;
  std::uint64_t offset_ = 0;    // bytes given to the sink
  std::uint32_t data_crc_ = 0;  // CRC-32 of those bytes, up to the data end
  bool failed_ = false, closed_ = false;
};

}  // namespace ramp::app::record
