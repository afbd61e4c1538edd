#include "app/record/mcap_records.hpp"

namespace ramp::app::record {
namespace {

template <class T>
void put_le(Bytes& out, T v) {
  for (std::size_t i = 0; i < sizeof(T); ++i) {
    out.push_back(static_cast<std::uint8_t>(static_cast<std::uint64_t>(v) >> (8 * i)));
  }
}

void patch_u32(Bytes& out, std::size_t at, std::uint32_t v) {
  for (std::size_t i = 0; i < 4; ++i) out[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
}

// A map or array: a uint32 byte length, then the entries f writes.
template <class F>
void put_sized32(Bytes& out, F&& f) {
  const std::size_t at = out.size();
  put_u32(out, 0);
  f();
  patch_u32(out, at, static_cast<std::uint32_t>(out.size() - at - 4));
}

void put_u16_u64_map(Bytes& out, const std::vector<std::pair<std::uint16_t, std::uint64_t>>& m) {
  put_sized32(out, [&] {
    for (const auto& [k, v] : m) {
      put_u16(out, k);
      put_u64(out, v);
    }
  });
}

// One record: opcode, length, then what f writes.
template <class F>
void put_record(Bytes& out, Op op, F&& f) {
  const RecordStart r = open_record(out, op);
  f();
  close_record(out, r);
}

}  // namespace

RecordStart open_record(Bytes& out, Op op) {
  RecordStart r{out.size()};
  put_u8(out, static_cast<std::uint8_t>(op));
  put_u64(out, 0);
  return r;
}

void close_record(Bytes& out, RecordStart r) {
  const std::uint64_t n = out.size() - r.at - kRecordPrefix;
  for (std::size_t i = 0; i < 8; ++i) out[r.at + 1 + i] = static_cast<std::uint8_t>(n >> (8 * i));
}

void put_u8(Bytes& out, std::uint8_t v) { out.push_back(v); }
void put_u16(Bytes& out, std::uint16_t v) { put_le(out, v); }
void put_u32(Bytes& out, std::uint32_t v) { put_le(out, v); }
void put_u64(Bytes& out, std::uint64_t v) { put_le(out, v); }

void put_string(Bytes& out, std::string_view s) {
  put_bytes32(out, reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
}

void put_bytes32(Bytes& out, const std::uint8_t* data, std::size_t n) {
  put_u32(out, static_cast<std::uint32_t>(n));
  out.insert(out.end(), data, data + n);
}

void put_header(Bytes& out, std::string_view profile, std::string_view library) {
  put_record(out, Op::kHeader, [&] {
    put_string(out, profile);
    put_string(out, library);
  });
}

void put_schema(Bytes& out, const Schema& s) {
  put_record(out, Op::kSchema, [&] {
    put_u16(out, s.id);
    put_string(out, s.name);
    put_string(out, s.encoding);
    put_string(out, s.data);
  });
}

void put_channel(Bytes& out, const Channel& c) {
  put_record(out, Op::kChannel, [&] {
    put_u16(out, c.id);
    put_u16(out, c.schema_id);
    put_string(out, c.topic);
    put_string(out, c.message_encoding);
    put_sized32(out, [&] {
      for (const auto& [k, v] : c.metadata) {
        put_string(out, k);
        put_string(out, v);
      }
    });
  });
}

void put_message(Bytes& out, const MessageHeader& h, const std::uint8_t* data, std::size_t n) {
  put_record(out, Op::kMessage, [&] {
    put_u16(out, h.channel_id);
    put_u32(out, h.sequence);
    put_u64(out, h.log_time_ns);
    put_u64(out, h.publish_time_ns);
    out.insert(out.end(), data, data + n);  // the rest of the record
  });
}

void put_chunk(Bytes& out, std::uint64_t start_ns, std::uint64_t end_ns,
               std::uint64_t uncompressed_size, std::uint32_t uncompressed_crc,
               std::string_view compression, const Bytes& records) {
  put_record(out, Op::kChunk, [&] {
    put_u64(out, start_ns);
    put_u64(out, end_ns);
    put_u64(out, uncompressed_size);
    put_u32(out, uncompressed_crc);
    put_string(out, compression);
    put_u64(out, records.size());  // records: uint64 length-prefixed
    out.insert(out.end(), records.begin(), records.end());
  });
}

void put_message_index(Bytes& out, std::uint16_t channel_id,
                       const std::vector<std::pair<std::uint64_t, std::uint64_t>>& entries) {
  put_record(out, Op::kMessageIndex, [&] {
    put_u16(out, channel_id);
    put_sized32(out, [&] {
      for (const auto& [t, off] : entries) {
        put_u64(out, t);
        put_u64(out, off);
      }
    });
  });
}

void put_chunk_index(Bytes& out, const ChunkIndex& c) {
  put_record(out, Op::kChunkIndex, [&] {
    put_u64(out, c.message_start_ns);
    put_u64(out, c.message_end_ns);
    put_u64(out, c.chunk_start);
    put_u64(out, c.chunk_length);
    put_u16_u64_map(out, c.message_index_offsets);
    put_u64(out, c.message_index_length);
    put_string(out, c.compression);
    put_u64(out, c.compressed_size);
    put_u64(out, c.uncompressed_size);
  });
}

void put_statistics(Bytes& out, const Statistics& s) {
  put_record(out, Op::kStatistics, [&] {
    put_u64(out, s.message_count);
    put_u16(out, s.schema_count);
    put_u32(out, s.channel_count);
    put_u32(out, 0);  // attachments
    put_u32(out, 0);  // metadata records
    put_u32(out, s.chunk_count);
    put_u64(out, s.message_start_ns);
    put_u64(out, s.message_end_ns);
    put_u16_u64_map(out, s.channel_message_counts);
  });
}

void put_summary_offset(Bytes& out, Op group, std::uint64_t start, std::uint64_t length) {
  put_record(out, Op::kSummaryOffset, [&] {
    put_u8(out, static_cast<std::uint8_t>(group));
    put_u64(out, start);
    put_u64(out, length);
  });
}

void put_data_end(Bytes& out, std::uint32_t data_crc) {
  put_record(out, Op::kDataEnd, [&] { put_u32(out, data_crc); });
}

void put_footer(Bytes& out, std::uint64_t summary_start, std::uint64_t summary_offset_start,
                std::uint32_t summary_crc) {
  put_record(out, Op::kFooter, [&] {
    put_u64(out, summary_start);
    put_u64(out, summary_offset_start);
    put_u32(out, summary_crc);
  });
}

}  // namespace ramp::app::record
