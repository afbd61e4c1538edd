// The MCAP writer's records and their cross-references, against the
// specification (https://mcap.dev/spec): what an indexed reader follows
// (footer -> summary offsets -> chunk indexes -> chunks and message indexes)
// must land on the records it names. @mcap/core reads real recordings in
// interop_mcap_record.
#include <gtest/gtest.h>
#include <zlib.h>
#include <zstd.h>

#include <random>

#include "app/record/mcap_writer.hpp"
#include "mcap_test_reader.hpp"

namespace ramp::app::record {
namespace {

using ramp::test::le;
using ramp::test::record_at;
using ramp::test::records;

struct VectorSink final : ByteSink {
  Bytes bytes;
  std::size_t fail_after = SIZE_MAX;  // bytes accepted before writes fail
  bool write(const std::uint8_t* d, std::size_t n) noexcept override {
    if (bytes.size() + n > fail_after) return false;
    bytes.insert(bytes.end(), d, d + n);
    return true;
  }
};

std::uint32_t crc(const std::uint8_t* d, std::size_t n) {
  return static_cast<std::uint32_t>(::crc32(0, d, static_cast<uInt>(n)));
}

TEST(McapRecords, HeaderIsOpcodeLengthAndTwoStrings) {
  Bytes out;
  put_header(out, "ros2", "ramp");
  // 0x01, uint64 length 16, then uint32 4 "ros2", uint32 4 "ramp" (little-endian).
  const Bytes want = {0x01, 16,  0,   0,   0, 0, 0, 0, 0,   4,   0,   0,  0,
                      'r',  'o', 's', '2', 4, 0, 0, 0, 'r', 'a', 'm', 'p'};
  EXPECT_EQ(out, want);
}

TEST(McapRecords, ChannelMetadataIsAMapWithItsByteLength) {
  Bytes out;
  put_channel(out, {3, 2, "/t", "cdr", {{"k", "vv"}}});
  const ramp::test::RecordView r = record_at(out, 0);
  EXPECT_EQ(r.op, 0x04);
  EXPECT_EQ(le(r.content, 2), 3u);
  EXPECT_EQ(le(r.content + 2, 2), 2u);
  EXPECT_EQ(ramp::test::str_at(r.content + 4), "/t");
  EXPECT_EQ(ramp::test::str_at(r.content + 10), "cdr");
  EXPECT_EQ(le(r.content + 17, 4), 4u + 1 + 4 + 2);  // map byte length
  EXPECT_EQ(r.length, 21u + 11);
}

// A recording of `n` random-sized messages on three channels, in small chunks.
struct Recording {
  VectorSink sink;
  std::vector<std::pair<std::uint16_t, std::uint64_t>> sent;  // channel, log time
  explicit Recording(int n, std::size_t chunk_bytes = 512) {
    McapWriter w(sink, {.profile = "ros2", .library = "test", .chunk_bytes = chunk_bytes});
    const std::uint16_t s = w.add_schema("pkg/msg/T", "ros2msg", "int32 a\n");
    const std::uint16_t c[3] = {w.add_channel(s, "/a", "cdr"), w.add_channel(s, "/b", "cdr"),
                                w.add_channel(s, "/c", "cdr")};
    std::mt19937 rng(7);
    Bytes payload;
    for (int i = 0; i < n; ++i) {
      payload.assign(8 + rng() % 200, static_cast<std::uint8_t>(i));
      const std::uint16_t ch = c[rng() % 3];
      const std::uint64_t t = 1'000'000'000ull + static_cast<std::uint64_t>(i) * 1000;
      EXPECT_TRUE(w.add_message(ch, t, t, payload.data(), payload.size()));
      sent.emplace_back(ch, t);
    }
    EXPECT_TRUE(w.close());
  }
};

TEST(McapWriter, BeginsAndEndsWithTheMagic) {
  const Recording r(10);
  const Bytes& b = r.sink.bytes;
  ASSERT_GT(b.size(), 16u);
  EXPECT_TRUE(std::equal(std::begin(kMagic), std::end(kMagic), b.begin()));
  EXPECT_TRUE(std::equal(std::begin(kMagic), std::end(kMagic), b.end() - 8));
  EXPECT_EQ(record_at(b, 8).op, static_cast<std::uint8_t>(Op::kHeader));
}

TEST(McapWriter, IndexesPointAtTheirRecords) {
  const Recording r(300);
  const Bytes& b = r.sink.bytes;
  const ramp::test::RecordView footer = record_at(b, b.size() - 8 - 9 - 20);
  ASSERT_EQ(footer.op, static_cast<std::uint8_t>(Op::kFooter));
  const std::uint64_t summary = le(footer.content, 8), offsets = le(footer.content + 8, 8);
  EXPECT_EQ(le(footer.content + 16, 4), crc(&b[summary], footer.at + 9 + 16 - summary));
  // The summary offsets name each group's opcode and span.
  std::vector<ramp::test::RecordView> chunk_indexes;
  for (const auto& so : records(b, offsets, footer.at)) {
    ASSERT_EQ(so.op, static_cast<std::uint8_t>(Op::kSummaryOffset));
    const std::uint64_t start = le(so.content + 1, 8), length = le(so.content + 9, 8);
    for (const auto& g : records(b, start, start + length)) {
      EXPECT_EQ(g.op, so.content[0]);
      if (g.op == static_cast<std::uint8_t>(Op::kChunkIndex)) chunk_indexes.push_back(g);
    }
  }
  ASSERT_GT(chunk_indexes.size(), 5u);
  std::size_t messages = 0;
  for (const auto& ci : chunk_indexes) {
    const ramp::test::RecordView chunk = record_at(b, le(ci.content + 16, 8));
    ASSERT_EQ(chunk.op, static_cast<std::uint8_t>(Op::kChunk));
    EXPECT_EQ(9 + chunk.length, le(ci.content + 24, 8));  // chunk_length: the whole record
    // Decompress the chunk; every message index entry is a message of its channel.
    const std::uint64_t raw_size = le(chunk.content + 16, 8);
    const std::uint8_t* data = chunk.content + 28 + 4 + 4 + 8;  // after "zstd" and the length
    Bytes raw(raw_size);
    ASSERT_EQ(ZSTD_decompress(raw.data(), raw.size(), data, le(chunk.content + 36, 8)), raw_size);
    EXPECT_EQ(le(chunk.content + 24, 4), crc(raw.data(), raw.size()));
    const std::uint32_t map_bytes = static_cast<std::uint32_t>(le(ci.content + 32, 4));
    for (std::uint32_t e = 0; e < map_bytes; e += 10) {
      const auto channel = static_cast<std::uint16_t>(le(ci.content + 36 + e, 2));
      const ramp::test::RecordView mi = record_at(b, le(ci.content + 38 + e, 8));
      ASSERT_EQ(mi.op, static_cast<std::uint8_t>(Op::kMessageIndex));
      EXPECT_EQ(le(mi.content, 2), channel);
      for (std::uint32_t k = 0; k < le(mi.content + 2, 4); k += 16) {
        const ramp::test::RecordView m = record_at(raw, le(mi.content + 6 + k + 8, 8));
        ASSERT_EQ(m.op, static_cast<std::uint8_t>(Op::kMessage));
        EXPECT_EQ(le(m.content, 2), channel);
        EXPECT_EQ(le(m.content + 6, 8), le(mi.content + 6 + k, 8));  // log time
        ++messages;
      }
    }
  }
  EXPECT_EQ(messages, r.sent.size());
}

TEST(McapWriter, StatisticsCountEveryMessageAndTheDataCrcCoversTheFile) {
  const Recording r(100);
  const Bytes& b = r.sink.bytes;
  const ramp::test::RecordView footer = record_at(b, b.size() - 8 - 9 - 20);
  const std::uint64_t summary = le(footer.content, 8);
  bool seen_stats = false;
  for (const auto& rec : records(b, summary, le(footer.content + 8, 8))) {
    if (rec.op != static_cast<std::uint8_t>(Op::kStatistics)) continue;
    seen_stats = true;
    EXPECT_EQ(le(rec.content, 8), r.sent.size());
    EXPECT_EQ(le(rec.content + 8, 2), 1u);   // schemas
    EXPECT_EQ(le(rec.content + 10, 4), 3u);  // channels
    EXPECT_EQ(le(rec.content + 26, 8), r.sent.front().second);
    EXPECT_EQ(le(rec.content + 34, 8), r.sent.back().second);
  }
  EXPECT_TRUE(seen_stats);
  const ramp::test::RecordView data_end = record_at(b, summary - 13);
  ASSERT_EQ(data_end.op, static_cast<std::uint8_t>(Op::kDataEnd));
  EXPECT_EQ(le(data_end.content, 4), crc(b.data(), data_end.at));
}

TEST(McapWriter, AFailedWriteIsReportedAndStopsTheFile) {
  VectorSink sink;
  sink.fail_after = 600;
  McapWriter w(sink, {.chunk_bytes = 256});
  const std::uint16_t c = w.add_channel(w.add_schema("pkg/msg/T", "ros2msg", ""), "/a", "cdr");
  const Bytes payload(100, 1);
  bool ok = true;
  for (int i = 0; i < 50 && ok; ++i) ok = w.add_message(c, i, i, payload.data(), payload.size());
  EXPECT_FALSE(ok);
  EXPECT_TRUE(w.failed());
  EXPECT_FALSE(w.add_message(c, 99, 99, payload.data(), payload.size()));
  EXPECT_FALSE(w.close());
}

TEST(McapWriter, AnUnknownChannelIsRefused) {
  VectorSink sink;
  McapWriter w(sink, {});
  const std::uint8_t byte = 0;
  EXPECT_FALSE(w.add_message(1, 0, 0, &byte, 1));
  EXPECT_FALSE(w.failed());
}

}  // namespace
}  // namespace ramp::app::record
