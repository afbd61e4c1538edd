#include "app/record/mcap_writer.hpp"

#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <stdexcept>

namespace ramp::app::record {
namespace {

std::uint32_t crc_update(std::uint32_t crc, const std::uint8_t* data, std::size_t n) {
  return static_cast<std::uint32_t>(::crc32(crc, data, static_cast<uInt>(n)));
}

}  // namespace

// One compression context, reused for every chunk.
struct McapWriter::Zstd {
  ZSTD_CCtx* ctx = ZSTD_createCCtx();
  ~Zstd() { ZSTD_freeCCtx(ctx); }
};

McapWriter::McapWriter(ByteSink& sink, WriterOptions options)
    : sink_(sink), options_(std::move(options)), zstd_(std::make_unique<Zstd>()) {
  if (zstd_->ctx == nullptr) throw std::runtime_error("record: cannot make a zstd context");
  chunk_.reserve(options_.chunk_bytes + (64u << 10));
  staging_.assign(std::begin(kMagic), std::end(kMagic));
  put_header(staging_, options_.profile, options_.library);
  emit(staging_);
}

McapWriter::~McapWriter() { close(); }

bool McapWriter::emit(const Bytes& bytes) {
  if (failed_) return false;
  if (!sink_.write(bytes.data(), bytes.size())) {
    failed_ = true;
    return false;
  }
  data_crc_ = crc_update(data_crc_, bytes.data(), bytes.size());
  offset_ += bytes.size();
  return true;
}

std::uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding,
                                     const std::string& data) {
  Schema s{static_cast<std::uint16_t>(schemas_.size() + 1), name, encoding, data};
  staging_.clear();
  put_schema(staging_, s);
  emit(staging_);
  schemas_.push_back(std::move(s));
  return schemas_.back().id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, const std::string& topic,
                                      const std::string& message_encoding) {
  ChannelState c;
  c.channel = {
      static_cast<std::uint16_t>(channels_.size() + 1), schema_id, topic, message_encoding, {}};
  staging_.clear();
  put_channel(staging_, c.channel);
  emit(staging_);
  channels_.push_back(std::move(c));
  return channels_.back().channel.id;
}

bool McapWriter::add_message(std::uint16_t channel_id, std::uint64_t log_time_ns,
                             std::uint64_t publish_time_ns, const std::uint8_t* data,
                             std::size_t n) {
  if (failed_ || closed_ || channel_id == 0 || channel_id > channels_.size()) return false;
  ChannelState& c = channels_[channel_id - 1];
  if (chunk_.empty()) chunk_start_ns_ = chunk_end_ns_ = log_time_ns;
  chunk_start_ns_ = std::min(chunk_start_ns_, log_time_ns);
  chunk_end_ns_ = std::max(chunk_end_ns_, log_time_ns);
  c.index.emplace_back(log_time_ns, chunk_.size());
  put_message(chunk_,
              {channel_id, static_cast<std::uint32_t>(c.messages), log_time_ns, publish_time_ns},
              data, n);
  ++c.messages;
  if (stats_.message_count == 0) stats_.message_start_ns = stats_.message_end_ns = log_time_ns;
  stats_.message_start_ns = std::min(stats_.message_start_ns, log_time_ns);
  stats_.message_end_ns = std::max(stats_.message_end_ns, log_time_ns);
  ++stats_.message_count;
  return chunk_.size() < options_.chunk_bytes || flush_chunk();
}

// The chunk record, then one message index per channel in it; their
// positions go to the chunk index of the summary.
bool McapWriter::flush_chunk() {
  if (chunk_.empty()) return !failed_;
  compressed_.resize(ZSTD_compressBound(chunk_.size()));
  const std::size_t z = ZSTD_compressCCtx(zstd_->ctx, compressed_.data(), compressed_.size(),
                                          chunk_.data(), chunk_.size(), options_.zstd_level);
  if (ZSTD_isError(z)) {
    failed_ = true;
    return false;
  }
  compressed_.resize(z);
  ChunkIndex ci;
  ci.message_start_ns = chunk_start_ns_;
  ci.message_end_ns = chunk_end_ns_;
  ci.chunk_start = offset_;
  ci.compression = "zstd";
  ci.compressed_size = z;
  ci.uncompressed_size = chunk_.size();
  staging_.clear();
  put_chunk(staging_, chunk_start_ns_, chunk_end_ns_, chunk_.size(),
            crc_update(0, chunk_.data(), chunk_.size()), ci.compression, compressed_);
  ci.chunk_length = staging_.size();
  for (ChannelState& c : channels_) {
    if (c.index.empty()) continue;
    ci.message_index_offsets.emplace_back(c.channel.id, offset_ + staging_.size());
    put_message_index(staging_, c.channel.id, c.index);
    c.index.clear();
  }
  ci.message_index_length = staging_.size() - ci.chunk_length;
  chunk_.clear();
  chunk_indexes_.push_back(std::move(ci));
  ++stats_.chunk_count;
  return emit(staging_);
}

// Schemas, channels, statistics and chunk indexes, each group found again
// through a summary offset record.
std::uint64_t McapWriter::put_summary(Bytes& out, std::uint64_t summary_start) {
  std::vector<std::pair<Op, std::pair<std::uint64_t, std::uint64_t>>> groups;
  const auto group = [&](Op op, auto&& write_group) {
    const std::size_t at = out.size();
    write_group();
    if (out.size() > at) groups.push_back({op, {summary_start + at, out.size() - at}});
  };
  group(Op::kSchema, [&] {
    for (const Schema& s : schemas_) put_schema(out, s);
  });
  group(Op::kChannel, [&] {
    for (const ChannelState& c : channels_) put_channel(out, c.channel);
  });
  group(Op::kStatistics, [&] {
    stats_.schema_count = static_cast<std::uint16_t>(schemas_.size());
    stats_.channel_count = static_cast<std::uint32_t>(channels_.size());
    stats_.channel_message_counts.clear();
    for (const ChannelState& c : channels_) {
      stats_.channel_message_counts.emplace_back(c.channel.id, c.messages);
    }
    put_statistics(out, stats_);
  });
  group(Op::kChunkIndex, [&] {
    for (const ChunkIndex& c : chunk_indexes_) put_chunk_index(out, c);
  });
  const std::uint64_t offsets_start = summary_start + out.size();
  for (const auto& [op, span] : groups) put_summary_offset(out, op, span.first, span.second);
  return offsets_start;
}

bool McapWriter::close() {
  if (closed_) return !failed_;
  closed_ = true;
  flush_chunk();
  staging_.clear();
  put_data_end(staging_, data_crc_);
  emit(staging_);
  // The summary, its offsets and the footer, whose CRC covers all of them up
  // to the CRC field itself.
  const std::uint64_t summary_start = offset_;
  staging_.clear();
  const std::uint64_t summary_offset_start = put_summary(staging_, summary_start);
  put_footer(staging_, summary_start, summary_offset_start, 0);
  const std::uint32_t crc = crc_update(0, staging_.data(), staging_.size() - 4);
  for (std::size_t i = 0; i < 4; ++i) {
    staging_[staging_.size() - 4 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
  }
  staging_.insert(staging_.end(), std::begin(kMagic), std::end(kMagic));
  return emit(staging_);
}

}  // namespace ramp::app::record
