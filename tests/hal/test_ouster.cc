// Ouster decoder against the SDK's own test captures and field digests.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "capture_util.hpp"
#include "md5.hpp"
#include "ramp/hal/lidar/lidar_driver.hpp"
#include "ramp/hal/lidar/ouster_decoder.hpp"
#include "shared_data.hpp"

namespace ramp::hal {
namespace {

using test::shared_path;

std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

LidarParams ouster_params() {
  LidarParams p;
  p.model = LidarModel::kOuster;
  p.min_range_m = 0.0;
  p.max_range_m = 500.0;
  return p;
}

struct Case {
  const char* pcap;
  const char* json;
  const char* digest;
  int beams;
};

// Per field, every packet's array in the SDK's shape and width
// (pixel fields (H, columns_per_packet) row-major; column fields (columns)).
std::map<std::string, std::string> digests(const std::string& pcap, const ouster::Layout& l) {
  std::map<std::string, test::Md5> md5;
  PcapReader reader(pcap);
  Datagram d;
  auto put = [&](const char* k, auto v) { md5[k].update(&v, sizeof v); };
  while (reader.next(d) == PcapReader::Next::kDatagram) {
    if (d.dst_port != 7502 || d.size != l.packet_bytes()) continue;
    const ouster::PacketView v(l, d.payload);
    const int C = l.columns_per_packet, H = l.pixels_per_column;
    for (int c = 0; c < C; ++c) put("TIMESTAMP", v.timestamp_ns(c));
    for (int c = 0; c < C; ++c) put("MEASUREMENT_ID", v.measurement_id(c));
    for (int c = 0; c < C; ++c) put("STATUS", v.status(c));
    for (int c = 0; c < C; ++c) put("ENCODER_COUNT", v.encoder_count(c));
    for (int c = 0; c < C; ++c) put("FRAME_ID", v.frame_id(c));
    for (int r = 0; r < H; ++r) {
      for (int c = 0; c < C; ++c) {
        put("RANGE", v.range_mm(c, r));
        put("SIGNAL", v.signal(c, r));
        put("NEAR_IR", v.near_ir(c, r));
        put("FLAGS", v.flags(c, r));
        if (l.profile == ouster::Profile::kLegacy) {
          put("REFLECTIVITY", v.reflectivity(c, r));
        } else {
          put("REFLECTIVITY", static_cast<std::uint8_t>(v.reflectivity(c, r)));
          for (int w = 0; w < 3; ++w) {
            const std::string key = "RAW32_WORD" + std::to_string(w + 1);
            const std::uint32_t x = v.raw32(c, r, w);
            md5[key].update(&x, 4);
          }
        }
      }
    }
  }
  std::map<std::string, std::string> out;
  for (auto& [k, m] : md5) out[k] = m.hex();
  return out;
}

class OusterCapture : public ::testing::TestWithParam<Case> {};

TEST_P(OusterCapture, OneFullFrameAndDigests) {
  const Case c = GetParam();
  RAMP_REQUIRE_SHARED(std::string("data/lidar/") + c.pcap);
  const auto meta = load_ouster_metadata(shared_path(std::string("data/lidar/") + c.json));
  ASSERT_EQ(meta.pixels_per_column, c.beams);
  OusterDecoder dec(ouster_params(), meta);
  const auto pcap = shared_path(std::string("data/lidar/") + c.pcap).string();
  auto scans = test::decode_capture(pcap, dec, 7502, true);
  ASSERT_EQ(scans.size(), 1u);
  EXPECT_TRUE(scans[0].info.complete);
  EXPECT_EQ(dec.last_frame_columns(), 1024);
  EXPECT_EQ(dec.counters().decoded, 64u);
  EXPECT_EQ(dec.counters().wrong_size, 0u);
  EXPECT_EQ(dec.counters().azimuth_gaps, 0u);
  EXPECT_EQ(dec.counters().bad_column, 0u);
  EXPECT_GT(scans[0].points.size(), 1024u * c.beams / 4);
  for (const auto& p : scans[0].points) {
    ASSERT_TRUE(std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.z_m));
    ASSERT_LT(p.ring, c.beams);
    ASSERT_GE(p.time_s, 0.0f);
    ASSERT_LT(p.time_s, 0.11f);  // one 10 Hz turn
  }

  const auto ref =
      nlohmann::json::parse(slurp(shared_path(std::string("data/lidar/ref/") + c.digest)));
  const auto ours = digests(pcap, dec.layout());
  int checked = 0;
  for (const auto& [field, hash] : ref.at("packet_hash").items()) {
    ASSERT_TRUE(ours.count(field)) << field;
    EXPECT_EQ(ours.at(field), hash.get<std::string>()) << field;
    ++checked;
  }
  EXPECT_GE(checked, 10);
}

INSTANTIATE_TEST_SUITE_P(Captures, OusterCapture,
                         ::testing::Values(Case{"ouster_OS-1-32-G_v2.1.1_1024x10_legacy.pcap",
                                                "ouster_OS-1-32-G_v2.1.1_1024x10_legacy.json",
                                                "ouster_OS-1-32-G_v2.1.1_1024x10_digest.json", 32},
                                           Case{"ouster_OS-2-128-U1_v2.3.0_1024x10_RNG19.pcap",
                                                "ouster_OS-2-128-U1_v2.3.0_1024x10_RNG19.json",
                                                "ouster_OS-2-128-U1_v2.3.0_1024x10_digest.json",
                                                128}));

// The legacy capture's 64 data packets, in order.
std::vector<std::vector<std::uint8_t>> legacy_packets() {
  PcapReader reader(shared_path("data/lidar/ouster_OS-1-32-G_v2.1.1_1024x10_legacy.pcap").string());
  Datagram d;
  std::vector<std::vector<std::uint8_t>> pkts;
  while (reader.next(d) == PcapReader::Next::kDatagram) {
    pkts.emplace_back(d.payload, d.payload + d.size);
  }
  return pkts;
}

TEST(Ouster, LatePacketsAndWrongSizeAreCounted) {
  RAMP_REQUIRE_SHARED("data/lidar/ouster_OS-1-32-G_v2.1.1_1024x10_legacy.pcap");
  const auto meta =
      load_ouster_metadata(shared_path("data/lidar/ouster_OS-1-32-G_v2.1.1_1024x10_legacy.json"));
  OusterDecoder dec(ouster_params(), meta);
  std::vector<std::vector<std::uint8_t>> pkts = legacy_packets();
  ASSERT_EQ(pkts.size(), 64u);
  // Skip packet 10: a gap of 16 measurement ids.
  for (std::size_t i = 0; i < pkts.size(); ++i) {
    if (i != 10) dec.decode(pkts[i].data(), pkts[i].size(), 0.0);
  }
  EXPECT_EQ(dec.counters().azimuth_gaps, 1u);
  dec.flush();
  EXPECT_TRUE(dec.assembler().scan_ready());
  EXPECT_FALSE(dec.assembler().completed_info().complete);
  // Packet 10 arrives after its frame was handed out: late.
  EXPECT_EQ(dec.decode(pkts[10].data(), pkts[10].size(), 0.0), DecodeStatus::kLate);
  EXPECT_EQ(dec.counters().late_packets, 1u);
  EXPECT_EQ(dec.decode(pkts[10].data(), 1212, 0.0), DecodeStatus::kWrongSize);
  // A 128-beam RNG19 packet fed to the 32-beam LEGACY decoder: wrong size.
  std::vector<std::uint8_t> big(24832, 0);
  EXPECT_EQ(dec.decode(big.data(), big.size(), 0.0), DecodeStatus::kWrongSize);
  EXPECT_EQ(dec.counters().wrong_size, 2u);
}

// The capture's one frame, its second half sent 2 s later by the sensor's
// clock: once with the frame id the sensor would have reached (20 frames on),
// once with the same id (a restart or a wrapped id). Either way the frame open
// at the silence ends there with only the columns from before it, and the
// columns after it make a frame of their own instead of being dropped as late.
TEST(Ouster, ASilenceEndsTheOpenFrame) {
  RAMP_REQUIRE_SHARED("data/lidar/ouster_OS-1-32-G_v2.1.1_1024x10_legacy.pcap");
  const auto meta =
      load_ouster_metadata(shared_path("data/lidar/ouster_OS-1-32-G_v2.1.1_1024x10_legacy.json"));
  for (const int frame_step : {20, 0}) {
    OusterDecoder dec(ouster_params(), meta);
    std::vector<std::vector<std::uint8_t>> pkts = legacy_packets();
    ASSERT_EQ(pkts.size(), 64u);
    const ouster::Layout& l = dec.layout();
    for (std::size_t i = 32; i < pkts.size(); ++i) {
      for (int c = 0; c < l.columns_per_packet; ++c) {
        std::uint8_t* col = pkts[i].data() + l.packet_header + c * l.column_bytes();
        std::uint64_t ts;
        std::uint16_t fid;
        std::memcpy(&ts, col, 8);
        std::memcpy(&fid, col + 10, 2);
        ts += 2'000'000'000u;
        fid = static_cast<std::uint16_t>(fid + frame_step);
        std::memcpy(col, &ts, 8);
        std::memcpy(col + 10, &fid, 2);
      }
    }
    for (std::size_t i = 0; i < 32; ++i) dec.decode(pkts[i].data(), pkts[i].size(), 0.0);
    EXPECT_EQ(dec.counters().silences, 0u);
    EXPECT_EQ(dec.decode(pkts[32].data(), pkts[32].size(), 0.0), DecodeStatus::kOk);
    EXPECT_EQ(dec.counters().silences, 1u) << frame_step;
    ASSERT_TRUE(dec.assembler().scan_ready()) << frame_step;
    EXPECT_FALSE(dec.assembler().completed_info().complete);
    EXPECT_EQ(dec.last_frame_columns(), 512) << "only the columns from before the silence";
    const core::ScanSlice first = dec.assembler().take_scan();
    ASSERT_GT(first.count, 0u);
    for (std::size_t k = 0; k < first.count; ++k) ASSERT_LT(first.points[k].time_s, 0.06f) << k;
    for (std::size_t i = 33; i < pkts.size(); ++i) {
      EXPECT_EQ(dec.decode(pkts[i].data(), pkts[i].size(), 0.0), DecodeStatus::kOk) << i;
    }
    dec.flush();
    EXPECT_EQ(dec.counters().late_packets, 0u) << frame_step;
    EXPECT_EQ(dec.last_frame_columns(), 512) << "the columns after the silence, a frame";
    EXPECT_EQ(dec.counters().silences, 1u);
  }
}

TEST(Ouster, SlicesEveryQuarterTurnThroughTheDriver) {
  RAMP_REQUIRE_SHARED("data/lidar/ouster_OS-2-128-U1_v2.3.0_1024x10_RNG19.pcap");
  LidarParams p = ouster_params();
  p.source = LidarSourceKind::kPcap;
  p.pcap_file = shared_path("data/lidar/ouster_OS-2-128-U1_v2.3.0_1024x10_RNG19.pcap").string();
  p.metadata_file = shared_path("data/lidar/ouster_OS-2-128-U1_v2.3.0_1024x10_RNG19.json").string();
  p.replay_rate = 0.0;
  p.data_port = 7502;
  p.position_port = 7503;
  p.slice_deg = 90.0;
  auto driver = LidarDriver::create(p);
  struct : LidarConsumer {
    std::size_t slices = 0, slice_points = 0, scans = 0, scan_points = 0;
    void on_slice(const core::ScanSlice& s) noexcept override {
      ++slices;
      slice_points += s.count;
    }
    void on_scan(const core::ScanSlice& s, const ScanInfo& info) noexcept override {
      ++scans;
      scan_points += s.count;
      complete = info.complete;
    }
    bool complete = false;
  } sink;
  while (driver->poll(sink, 16) == LidarDriver::Poll::kPackets) {
  }
  EXPECT_EQ(sink.scans, 1u);
  EXPECT_TRUE(sink.complete);
  EXPECT_EQ(sink.slices, 4u);
  EXPECT_EQ(sink.slice_points, sink.scan_points);
}

TEST(Ouster, MetadataErrorsAreClear) {
  EXPECT_THROW(parse_ouster_metadata("{"), std::runtime_error);
  EXPECT_THROW(parse_ouster_metadata("{\"data_format\": {}}"), std::runtime_error);
  EXPECT_THROW(load_ouster_metadata("/nonexistent.json"), std::runtime_error);
  // A number beyond double's range: nlohmann's out_of_range, not a parse_error
  // (found by the fuzzer: it escaped as an uncaught exception).
  EXPECT_THROW(parse_ouster_metadata("{\"data_format\": {\"pixels_per_column\": 1e340}}"),
               std::runtime_error);
}

}  // namespace
}  // namespace ramp::hal
