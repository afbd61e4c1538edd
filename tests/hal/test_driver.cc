// LidarDriver end to end on a recording, and the PCD writer of `ramp decode`.
#include <gtest/gtest.h>

#include <filesystem>

#include "app/io/pcd_writer.hpp"
#include "pcd_ref.hpp"
#include "ramp/hal/lidar/lidar_driver.hpp"
#include "shared_data.hpp"

namespace ramp::hal {
namespace {

using test::shared_path;

struct Counting : LidarConsumer {
  std::size_t slices = 0, slice_points = 0, scans = 0, scan_points = 0, positions = 0;
  void on_slice(const core::ScanSlice& s) noexcept override {
    ++slices;
    slice_points += s.count;
  }
  void on_scan(const core::ScanSlice& s, const ScanInfo&) noexcept override {
    ++scans;
    scan_points += s.count;
  }
  void on_position(const VelodynePosition&) noexcept override { ++positions; }
};

TEST(LidarDriver, ReplaysAPcapWithSlicesScansAndPositions) {
  RAMP_REQUIRE_SHARED("data/lidar/mrpt_sample_velodyne_vlp16_gps.pcap");
  LidarParams p;
  p.model = LidarModel::kVlp16;
  p.source = LidarSourceKind::kPcap;
  p.pcap_file = shared_path("data/lidar/mrpt_sample_velodyne_vlp16_gps.pcap").string();
  p.replay_rate = 0.0;
  p.slice_deg = 90.0;
  auto driver = LidarDriver::create(p);
  Counting c;
  while (driver->poll(c, 32) == LidarDriver::Poll::kPackets) {
  }
  EXPECT_EQ(c.scans, 5u);  // 4 wraps + the trailing partial turn
  EXPECT_EQ(c.positions, 57u);
  // Every point reaches the consumer both in a slice and in its scan.
  EXPECT_EQ(c.slice_points, c.scan_points);
  EXPECT_GE(c.slices, 4u * 4);
  EXPECT_EQ(driver->poll(c, 1), LidarDriver::Poll::kEnd);

  // The allowlist drops everything from another address (counted).
  p.allowed_sources = {"10.0.0.99"};
  auto strict = LidarDriver::create(p);
  Counting none;
  while (strict->poll(none, 32) == LidarDriver::Poll::kPackets) {
  }
  EXPECT_EQ(none.scan_points, 0u);
  EXPECT_EQ(strict->counters().wrong_source, 350u);
}

TEST(LidarDriver, ConfigErrorsThrow) {
  LidarParams p;
  p.source = LidarSourceKind::kPcap;
  EXPECT_THROW(LidarDriver::create(p), std::invalid_argument);
  p.pcap_file = "/nonexistent.pcap";
  EXPECT_THROW(LidarDriver::create(p), std::runtime_error);
  p.model = LidarModel::kOuster;
  p.pcap_file.clear();
  p.source = LidarSourceKind::kUdp;
  p.data_port = 0;
  EXPECT_THROW(LidarDriver::create(p), std::invalid_argument);  // no metadata_file
}

TEST(PcdWriter, WritesXyzirtBinary) {
  std::vector<core::LidarPoint> pts(3);
  for (int i = 0; i < 3; ++i) {
    pts[i].x_m = 1.0f + i;
    pts[i].y_m = -2.0f;
    pts[i].z_m = 0.5f;
    pts[i].intensity = 7.0f;
    pts[i].ring = static_cast<std::uint16_t>(i);
    pts[i].time_s = 0.01f * i;
  }
  const std::string path = ::testing::TempDir() + "/t.pcd";
  app::write_pcd_xyzirt(path, {pts.data(), pts.size(), 0.0});
  const auto c = test::read_pcd(path);
  ASSERT_EQ(c.points, 3u);
  EXPECT_EQ(c.stride, 22u);
  EXPECT_FLOAT_EQ(c.get(2, "x"), 3.0f);
  EXPECT_FLOAT_EQ(c.get(1, "y"), -2.0f);
  EXPECT_EQ(c.get(2, "ring"), 2.0);
  EXPECT_FLOAT_EQ(c.get(1, "time"), 0.01f);
}

}  // namespace
}  // namespace ramp::hal

namespace ramp::app {
int cmd_decode(int argc, char** argv);
}

namespace ramp::hal {
namespace {

int run_decode(std::vector<std::string> args) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  return app::cmd_decode(static_cast<int>(argv.size()), argv.data());
}

TEST(DecodeCli, WritesOnePcdPerScan) {
  RAMP_REQUIRE_SHARED("data/lidar/mrpt_sample_velodyne_hdl32.pcap");
  const std::string out = ::testing::TempDir() + "/decode_hdl";
  std::filesystem::remove_all(out);
  ASSERT_EQ(run_decode({"decode", "--pcap",
                        shared_path("data/lidar/mrpt_sample_velodyne_hdl32.pcap").string(),
                        "--sensor", "hdl32e", "--out", out}),
            0);
  // 3 wraps through 0 deg plus the trailing partial turn.
  for (int i = 0; i < 4; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "/scan_%04d.pcd", i);
    ASSERT_TRUE(std::filesystem::exists(out + name)) << name;
    EXPECT_GT(test::read_pcd(out + name).points, 1000u);
  }
  EXPECT_FALSE(std::filesystem::exists(out + "/scan_0004.pcd"));
}

TEST(DecodeCli, OusterWithMetadataAndErrors) {
  RAMP_REQUIRE_SHARED("data/lidar/ouster_OS-1-32-G_v2.1.1_1024x10_legacy.pcap");
  const std::string out = ::testing::TempDir() + "/decode_os1";
  ASSERT_EQ(
      run_decode({"decode", "--pcap",
                  shared_path("data/lidar/ouster_OS-1-32-G_v2.1.1_1024x10_legacy.pcap").string(),
                  "--sensor", "ouster", "--metadata",
                  shared_path("data/lidar/ouster_OS-1-32-G_v2.1.1_1024x10_legacy.json").string(),
                  "--out", out}),
      0);
  EXPECT_TRUE(std::filesystem::exists(out + "/scan_0000.pcd"));
  // Wrong model for the capture: a clear failure, not a crash.
  EXPECT_EQ(run_decode({"decode", "--pcap",
                        shared_path("data/lidar/extra/lidarutils_velodyne_vlp16.pcap").string(),
                        "--sensor", "vlp16", "--out", out + "_x"}),
            1);
  EXPECT_EQ(run_decode({"decode", "--sensor", "nope", "--out", out}), 2);
  EXPECT_EQ(
      run_decode({"decode", "--pcap", "/nonexistent.pcap", "--sensor", "vlp16", "--out", out}), 1);
}

}  // namespace
}  // namespace ramp::hal
