// The records of an MCAP file (https://mcap.dev/spec, major version 0) as
// bytes: little-endian integers, strings and byte arrays with a uint32 length,
// maps with a uint32 byte length, each record an opcode and a uint64 content
// length. Pure byte writing: no files, no compression (mcap_writer does both
// jobs above this).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ramp::app::record {

using Bytes = std::vector<std::uint8_t>;

// The 8 bytes that begin and end every MCAP file: 0x89 "MCAP" '0' "\r\n".
inline constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum class Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// The opcode and the length, then the content; the length is filled in by
// close_record once the content is written.
struct RecordStart {
  std::size_t at = 0;  // offset of the opcode in the buffer
};
RecordStart open_record(Bytes& out, Op op);
void close_record(Bytes& out, RecordStart r);
inline constexpr std::size_t kRecordPrefix = 9;  // opcode + uint64 length

void put_u8(Bytes& out, std::uint8_t v);
void put_u16(Bytes& out, std::uint16_t v);
void put_u32(Bytes& out, std::uint32_t v);
void put_u64(Bytes& out, std::uint64_t v);
void put_string(Bytes& out, std::string_view s);                        // uint32 length + bytes
void put_bytes32(Bytes& out, const std::uint8_t* data, std::size_t n);  // uint32 length + bytes

struct Schema {
  std::uint16_t id = 0;
  std::string name, encoding, data;
};
struct Channel {
  std::uint16_t id = 0, schema_id = 0;
  std::string topic, message_encoding;
  std::vector<std::pair<std::string, std::string>> metadata;
};
struct MessageHeader {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0, publish_time_ns = 0;
};
struct ChunkIndex {
  std::uint64_t message_start_ns = 0, message_end_ns = 0;
  std::uint64_t chunk_start = 0, chunk_length = 0;
  std::vector<std::pair<std::uint16_t, std::uint64_t>> message_index_offsets;
  std::uint64_t message_index_length = 0;
  std::string compression;
  std::uint64_t compressed_size = 0, uncompressed_size = 0;
};
struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0, chunk_count = 0;
  std::uint64_t message_start_ns = 0, message_end_ns = 0;
  std::vector<std::pair<std::uint16_t, std::uint64_t>> channel_message_counts;
};

void put_header(Bytes& out, std::string_view profile, std::string_view library);
void put_schema(Bytes& out, const Schema& s);
void put_channel(Bytes& out, const Channel& c);
void put_message(Bytes& out, const MessageHeader& h, const std::uint8_t* data, std::size_t n);
// A chunk record around `records` (already compressed as `compression` says).
void put_chunk(Bytes& out, std::uint64_t start_ns, std::uint64_t end_ns,
               std::uint64_t uncompressed_size, std::uint32_t uncompressed_crc,
               std::string_view compression, const Bytes& records);
// (log time, offset of the message record in the chunk's uncompressed records)
void put_message_index(Bytes& out, std::uint16_t channel_id,
                       const std::vector<std::pair<std::uint64_t, std::uint64_t>>& entries);
void put_chunk_index(Bytes& out, const ChunkIndex& c);
void put_statistics(Bytes& out, const Statistics& s);
void put_summary_offset(Bytes& out, Op group, std::uint64_t start, std::uint64_t length);
void put_data_end(Bytes& out, std::uint32_t data_crc);
void put_footer(Bytes& out, std::uint64_t summary_start, std::uint64_t summary_offset_start,
                std::uint32_t summary_crc);

}  // namespace ramp::app::record
