// The classifier's figures on the labelled real frames (shared data/ground;
// skipped when absent): the targets, F1 >= 96 averaged over the four
// frames and ground precision >= 95 on every one.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "ramp/core/map/ground_score.hpp"
#include "ramp/core/map/rolling_terrain_map.hpp"
#include "scan_files.hpp"
#include "shared_data.hpp"

namespace ramp::core {
namespace {

constexpr double kPrecisionFloor = 95.0;
constexpr double kMeanF1Floor = 96.0;

TEST(GroundReal, LabelledFramesScoreUnderTheProtocol) {
  for (const char* frame : test::kGroundFrames) {
    RAMP_REQUIRE_SHARED(std::string(frame) + ".bin");
  }
  RollingTerrainMap map(MapParams{});
  double f1_sum = 0.0;
  for (const char* frame : test::kGroundFrames) {
    const auto base = test::shared_path(frame).string();
    const auto pts = test::read_kitti_bin(base + ".bin");
    const auto labels = test::read_labels(base + ".label");
    ASSERT_EQ(pts.size(), labels.size());
    StampedPose pose;
    ASSERT_EQ(map.update({pts.data(), pts.size(), 0.0}, {&pose, 1}), MapUpdateStatus::kOk);
    const GroundScore s = score_ground(pts, labels, map.last_points().cls, guess_label_set(labels));
    std::printf("%s: P %.2f R %.2f F1 %.2f\n", frame, s.precision(), s.recall(), s.f1());
    EXPECT_GE(s.precision(), kPrecisionFloor) << frame;
    f1_sum += s.f1();
  }
  EXPECT_GE(f1_sum / 4.0, kMeanF1Floor);
}

}  // namespace
}  // namespace ramp::core
