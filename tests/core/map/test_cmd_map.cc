// `ramp map` end to end on small synthetic clouds (KITTI .bin and PCD).
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "app/cli/commands.hpp"
#include "app/io/cloud_reader.hpp"
#include "app/io/image_io.hpp"

namespace {

namespace fs = std::filesystem;

// Flat ground 1.7 m below the sensor (rings 4..12 m) and a 1 m post at (6, 0).
std::vector<float> scene_xyzi() {
  std::vector<float> v;
  for (int ring = 0; ring < 40; ++ring) {
    const float r = 4.0f + 0.2f * static_cast<float>(ring);
    for (int k = 0; k < 720; ++k) {
      const float a = 6.2831853f * static_cast<float>(k) / 720.0f;
      v.insert(v.end(), {r * std::cos(a), r * std::sin(a), -1.7f, 0.0f});
    }
  }
  for (float z = -1.6f; z < -0.6f; z += 0.05f) v.insert(v.end(), {6.05f, 0.05f, z, 0.0f});
  return v;
}

int run_map(std::vector<std::string> args) {
  args.insert(args.begin(), "map");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  return ramp::app::cmd_map(static_cast<int>(argv.size()), argv.data());
}

// Grey level of the cell containing (x, y) in a map.pgm with origin -25,-25 at 0.2 m.
int grey_at(const std::vector<std::uint8_t>& px, int w, int h, double x, double y) {
  const int c = static_cast<int>((x + 25.0) / 0.2);
  const int r = static_cast<int>((y + 25.0) / 0.2);
  return px[static_cast<std::size_t>(h - 1 - r) * static_cast<std::size_t>(w) +
            static_cast<std::size_t>(c)];
}

class CmdMap : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("ramp_cmd_map_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const auto v = scene_xyzi();
    std::ofstream(dir_ / "scan.bin", std::ios::binary)
        .write(reinterpret_cast<const char*>(v.data()),
               static_cast<std::streamsize>(v.size() * sizeof(float)));
    std::ofstream yaml(dir_ / "map.yaml");
    yaml << "map:\n  size_m: 50.0\n";
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(CmdMap, WritesAMapDirectoryTheRosWay) {
  const std::string out = (dir_ / "out").string();
  ASSERT_EQ(run_map({"--cloud", (dir_ / "scan.bin").string(), "--pose", "0,0,1.7,0,0,0", "--config",
                     (dir_ / "map.yaml").string(), "--out", out}),
            0);
  for (const char* f :
       {"map.pgm", "map.yaml", "elevation.npy", "slope.npy", "ground_mask.npy", "map.png"}) {
    EXPECT_TRUE(fs::exists(fs::path(out) / f)) << f;
  }
  int w = 0, h = 0;
  const auto px = ramp::app::read_pgm(out + "/map.pgm", w, h);
  ASSERT_EQ(w, 250);
  ASSERT_EQ(h, 250);
  EXPECT_EQ(grey_at(px, w, h, 8.1, 3.1), 254);   // free
  EXPECT_EQ(grey_at(px, w, h, 6.05, 0.05), 0);   // the post
  EXPECT_EQ(grey_at(px, w, h, 1.1, 0.1), 205);   // shadow: unknown
  EXPECT_EQ(grey_at(px, w, h, 20.1, 0.1), 205);  // beyond the returns
  int rows = 0, cols = 0;
  const auto elevation = ramp::app::read_npy_f32(out + "/elevation.npy", rows, cols);
  ASSERT_EQ(rows, 250);
  const int c = static_cast<int>((8.1 + 25.0) / 0.2), r = static_cast<int>((0.1 + 25.0) / 0.2);
  EXPECT_NEAR(elevation[static_cast<std::size_t>(r * cols + c)], 0.0f, 0.01f);
}

TEST_F(CmdMap, ReadsPcdAndScoresLabels) {
  const auto v = scene_xyzi();
  {
    std::ofstream pcd(dir_ / "scan.pcd");
    pcd.precision(9);
    pcd << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\n"
           "COUNT 1 1 1 1\nWIDTH "
        << v.size() / 4 << "\nHEIGHT 1\nPOINTS " << v.size() / 4 << "\nDATA ascii\n";
    for (std::size_t i = 0; i < v.size(); i += 4) {
      pcd << v[i] << ' ' << v[i + 1] << ' ' << v[i + 2] << ' ' << v[i + 3] << '\n';
    }
  }
  const auto pts = ramp::app::read_cloud((dir_ / "scan.pcd").string());
  ASSERT_EQ(pts.size(), v.size() / 4);
  EXPECT_FLOAT_EQ(pts[1].y_m, v[5]);
  // Labels: ground is road (40), the post is a pole (80).
  std::vector<std::uint32_t> labels(pts.size(), 40);
  for (std::size_t i = 40 * 720; i < labels.size(); ++i) labels[i] = 80;
  std::ofstream(dir_ / "scan.label", std::ios::binary)
      .write(reinterpret_cast<const char*>(labels.data()),
             static_cast<std::streamsize>(labels.size() * 4));
  ::testing::internal::CaptureStdout();
  const int rc = run_map({"--cloud", (dir_ / "scan.pcd").string(), "--labels",
                          (dir_ / "scan.label").string(), "--pose", "0,0,1.7,0,0,0", "--method",
                          "raytrace", "--out", (dir_ / "out").string()});
  const std::string text = ::testing::internal::GetCapturedStdout();
  ASSERT_EQ(rc, 0) << text;
  EXPECT_NE(text.find("ground (SemanticKITTI protocol): precision 100.00"), std::string::npos)
      << text;
}

TEST_F(CmdMap, UsageErrorsExitTwo) {
  EXPECT_EQ(run_map({"--cloud", "x.bin"}), 2);
  EXPECT_EQ(run_map({"--cloud", "x.bin", "--out", "o", "--method", "magic"}), 2);
  EXPECT_EQ(run_map({"--cloud", "x.bin", "--out", "o", "--pose", "1,2"}), 2);
  EXPECT_EQ(run_map({"--cloud", (dir_ / "missing.bin").string(), "--out", (dir_ / "o").string()}),
            1);
}

}  // namespace
