// The Velodyne calibration file (yaml-cpp): the published tables read back as
// the built-in ones, and a malformed file refused with its file, line and key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "ramp/hal/lidar/velodyne_calibration.hpp"
#include "shared_data.hpp"

namespace ramp::hal {
namespace {

using test::shared_path;

TEST(VelodyneCalibration, BuiltinMatchesPublishedTables) {
  RAMP_REQUIRE_SHARED("data/lidar/ref/calib/cal_VeloView-VLP-32C.yaml");
  const std::pair<LidarModel, const char*> cases[] = {
      {LidarModel::kVlp32c, "data/lidar/ref/calib/cal_VeloView-VLP-32C.yaml"},
      {LidarModel::kVlp16, "data/lidar/ref/calib/cal_VLP16db.yaml"},
      {LidarModel::kHdl32e, "data/lidar/ref/calib/cal_32db.yaml"}};
  for (const auto& [model, file] : cases) {
    const auto b = builtin_calibration(model);
    const auto f = load_velodyne_calibration(shared_path(file));
    ASSERT_EQ(b.lasers.size(), f.lasers.size()) << file;
    for (std::size_t i = 0; i < b.lasers.size(); ++i) {
      EXPECT_NEAR(b.lasers[i].vert_correction_rad, f.lasers[i].vert_correction_rad, 2e-4)
          << file << i;
      EXPECT_NEAR(b.lasers[i].rot_correction_rad, f.lasers[i].rot_correction_rad, 2e-4)
          << file << i;
      EXPECT_EQ(b.lasers[i].ring, f.lasers[i].ring) << file << i;
    }
  }
  EXPECT_THROW(parse_velodyne_calibration("foo: 1\n"), std::runtime_error);
  EXPECT_THROW(load_velodyne_calibration("/nonexistent.yaml"), std::runtime_error);
}

// A VLP-16 table in the ROS drivers' flow style, one record a line (record i
// on line i + 3); `bad` replaces the record on `bad_line` (0: none).
std::string table(int bad_line = 0, const std::string& bad = "") {
  std::string text = "# a VLP-16\nlasers:\n";
  for (int i = 0; i < 16; ++i) {
    text += i + 3 == bad_line ? bad
                              : "- {laser_id: " + std::to_string(i) + ", rot_correction: 0.0, " +
                                    "vert_correction: " + std::to_string(0.01 * i) + "}";
    text += "\n";
  }
  return text + "num_lasers: 16\n";
}

// The message `text` is refused with, read from a file.
std::string refusal(const std::string& text, const std::string& path) {
  std::ofstream(path) << text;
  try {
    (void)load_velodyne_calibration(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "accepted";
}

TEST(VelodyneCalibration, MalformedFileNamesFileLineAndKey) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "ramp_test_calibration.yaml").string();
  std::ofstream(path) << table();
  EXPECT_EQ(load_velodyne_calibration(path).lasers.size(), 16u);

  const std::string number =
      refusal(table(5, "- {laser_id: 2, rot_correction: 0.0, vert_correction: up}"), path);
  EXPECT_EQ(number, path +
                        ": line 5, column 55: lasers[2].vert_correction: found 'up', allowed: a "
                        "finite number (rad)");
  const std::string id = refusal(table(4, "- {laser_id: 16, vert_correction: 0.5}"), path);
  EXPECT_EQ(id, path +
                    ": line 4, column 14: lasers[1].laser_id: found '16', allowed: a laser "
                    "index 0..15");
  const std::string twice = refusal(table(4, "- {laser_id: 0, vert_correction: 0.5}"), path);
  EXPECT_NE(twice.find(path + ": line 4, column 3: lasers[1].laser_id: laser 0 given twice"),
            std::string::npos)
      << twice;
  const std::string record = refusal(table(6, "- 0.25"), path);
  EXPECT_NE(record.find(path + ": line 6, column 3: lasers[3]: found '0.25', allowed: a mapping"),
            std::string::npos)
      << record;
  const std::string syntax = refusal(table(7, "- {laser_id: 4, vert_correction: [0.1}"), path);
  EXPECT_NE(syntax.find(path + ": line 7, column "), std::string::npos) << syntax;
  EXPECT_NE(syntax.find("YAML syntax error"), std::string::npos) << syntax;
  const std::string count = refusal("lasers:\n- {laser_id: 0}\n", path);
  EXPECT_EQ(count, path + ": line 2, column 1: lasers: 1 lasers, allowed: 16 or 32");
  const std::string missing = refusal("num_lasers: 16\n", path);
  EXPECT_EQ(
      missing,
      path + ": line 1, column 1: lasers: found nothing, allowed: a list of per-laser records");
  std::filesystem::remove(path);
  EXPECT_THROW(load_velodyne_calibration(path), std::runtime_error);
}

}  // namespace
}  // namespace ramp::hal
