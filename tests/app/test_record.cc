// The recording above the writer: files and their rotation, failures counted
// and never thrown, ROS 2 definitions composed from the table, CDR bytes of a
// sample, and the record.* keys.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "app/config/settings.hpp"
#include "app/record/cdr.hpp"
#include "app/record/mcap_file.hpp"
#include "app/record/ros2msg.hpp"
#include "config_problems.hpp"
#include "geometry_msgs.h"
#include "mcap_test_reader.hpp"

namespace ramp::app::record {
namespace {

namespace fs = std::filesystem;

Bytes read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), {});
}

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("ramp-record-" + std::to_string(::getpid()));
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
};

TEST(RecordFiles, NamesTheFollowingFilesBeforeTheExtension) {
  EXPECT_EQ(McapFileSet::file_name("out/run.mcap", 0), "out/run.mcap");
  EXPECT_EQ(McapFileSet::file_name("out/run.mcap", 2), "out/run_2.mcap");
  EXPECT_EQ(McapFileSet::file_name("a.dir/run", 1), "a.dir/run_1");
}

TEST(RecordFiles, RotatesBySizeAndEachFileIsComplete) {
  TempDir dir;
  RecordCounters counters;
  const std::string path = (dir.path / "run.mcap").string();
  {
    McapFileSet files({path, 4000, {.chunk_bytes = 1024}}, counters);
    const std::uint16_t a = files.add_channel("/a", "pkg/msg/T", "int32 a\n");
    const std::uint16_t b = files.add_channel("/b", "pkg/msg/T", "int32 a\n");
    // Random bytes (seeded): zstd leaves them their size.
    std::mt19937 rng(11);
    Bytes payload(300);
    for (int i = 0; i < 60; ++i) {
      for (auto& x : payload) x = static_cast<std::uint8_t>(rng());
      files.write(i % 2 ? a : b, i, payload.data(), payload.size(), 0);
    }
  }
  EXPECT_EQ(counters.messages.load(), 60u);
  EXPECT_EQ(counters.write_failures.load(), 0u);
  ASSERT_GE(counters.files.load(), 3u);
  for (std::uint64_t i = 0; i < counters.files.load(); ++i) {
    const Bytes b = read_file(McapFileSet::file_name(path, static_cast<int>(i)));
    ASSERT_GT(b.size(), 16u) << i;
    EXPECT_TRUE(std::equal(std::begin(kMagic), std::end(kMagic), b.end() - 8)) << i;
    // Every file declares the one schema and both channels before its messages.
    const auto recs = ramp::test::records(b, 8, b.size() - 8);
    ASSERT_GE(recs.size(), 4u);
    EXPECT_EQ(recs[1].op, static_cast<std::uint8_t>(Op::kSchema));
    EXPECT_EQ(recs[2].op, static_cast<std::uint8_t>(Op::kChannel));
    EXPECT_EQ(recs[3].op, static_cast<std::uint8_t>(Op::kChannel));
  }
}

TEST(RecordFiles, AnUnwritablePathIsCountedNotThrown) {
  RecordCounters counters;
  McapFileSet files({"/nonexistent-dir/run.mcap", 0, {}}, counters);
  const std::uint16_t a = files.add_channel("/a", "pkg/msg/T", "");
  const std::uint8_t byte = 1;
  files.write(a, 1, &byte, 1, 1'000);           // within the back-off: not retried
  files.write(a, 2, &byte, 1, 10'000'000'000);  // retried, fails again
  EXPECT_EQ(counters.open_failures.load(), 2u);
  EXPECT_EQ(counters.write_failures.load(), 2u);
  EXPECT_EQ(counters.messages.load(), 0u);
}

TEST(Ros2Msg, NamesFollowRos2) {
  EXPECT_EQ(ros_type_name("nav_msgs::msg::dds_::OccupancyGrid_"), "nav_msgs/msg/OccupancyGrid");
  EXPECT_EQ(ros_type_name(geometry_msgs_msg_dds__PoseStamped__desc.m_typename),
            "geometry_msgs/msg/PoseStamped");
}

// rosbag2's layout: the type's text, then each type it reaches once, after
// 80 '=' and "MSG: pkg/Name".
TEST(Ros2Msg, AppendsEveryDependencyOnce) {
  const std::string d = ros2msg_definition("nav_msgs/msg/Path");
  EXPECT_EQ(d.rfind("std_msgs/Header header\ngeometry_msgs/PoseStamped[] poses\n", 0), 0u);
  const std::string sep = std::string(80, '=') + "\nMSG: ";
  for (const char* t : {"std_msgs/Header", "builtin_interfaces/Time", "geometry_msgs/PoseStamped",
                        "geometry_msgs/Pose", "geometry_msgs/Point", "geometry_msgs/Quaternion"}) {
    const std::string block = sep + t + "\n";
    const std::size_t at = d.find(block);
    EXPECT_NE(at, std::string::npos) << t;
    EXPECT_EQ(d.find(block, at + 1), std::string::npos) << t << " twice";
  }
  EXPECT_THROW((void)ros2msg_definition("pkg/msg/Unknown"), std::invalid_argument);
}

TEST(Cdr, EncapsulationHeaderThenLittleEndianFields) {
  geometry_msgs_msg_dds__PoseStamped_ m{};
  m.header.stamp = {1700000000, 250};
  m.header.frame_id = const_cast<char*>("odom");
  m.pose.position.x = 2.5;
  CdrSerializer cdr;
  const Bytes& b = cdr.serialize(&geometry_msgs_msg_dds__PoseStamped__desc, &m);
  ASSERT_GE(b.size(), 4u + 8 + 4 + 5 + 3 + 56);
  EXPECT_EQ(Bytes(b.begin(), b.begin() + 4), (Bytes{0, 1, 0, 0}));  // CDR_LE
  EXPECT_EQ(ramp::test::le(&b[4], 4), 1700000000u);
  EXPECT_EQ(ramp::test::le(&b[8], 4), 250u);
  EXPECT_EQ(ramp::test::le(&b[12], 4), 5u);  // "odom" and its NUL
  double x = 0;
  std::memcpy(&x, &b[4 + 24], 8);  // position.x, 8-aligned after the string
  EXPECT_EQ(x, 2.5);
  // The buffer is reused: a second sample gives its own bytes.
  m.header.frame_id = const_cast<char*>("map");
  EXPECT_EQ(ramp::test::le(&cdr.serialize(&geometry_msgs_msg_dds__PoseStamped__desc, &m)[12], 4),
            4u);
}

TEST(RecordSettings, APathNeedsDds) {
  const auto problems =
      ramp::test::config_problems("dds:\n  enabled: false\nrecord:\n  path: run.mcap\n");
  EXPECT_TRUE(ramp::test::any_contains(problems, "record.path: found 'run.mcap'"));
}

TEST(RecordSettings, OutOfRangeKeysNameTheKey) {
  const auto problems = ramp::test::config_problems("record:\n  zstd_level: 30\n");
  EXPECT_TRUE(ramp::test::any_contains(problems, "record.zstd_level: found '30'"));
}

}  // namespace
}  // namespace ramp::app::record
