// Bad input is counted and rejected, never a crash.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "ramp/core/map/rolling_terrain_map.hpp"

namespace ramp::core {
namespace {

TEST(MapRobustness, NonFiniteAndSelfHitPointsAreCountedAndRejected) {
  MapParams p;
  p.size_m = 20.0;
  RollingTerrainMap map(p);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<LidarPoint> pts = {
      {nan, 0, 0, 0, 0, 0, 0, 0},  {1, inf, 0, 0, 0, 0, 0, 0},  {1, 1, -inf, 0, 0, 0, 0, 0},
      {5, 0, -1, 0, nan, 0, 0, 0}, {0.1f, 0, 0, 0, 0, 0, 0, 0},  // self-hit
      {5, 0, -1, 0, 0, 0, 0, 0},   {500, 0, -1, 0, 0, 0, 0, 0},  // out of map
  };
  StampedPose pose;
  pose.pose.translation_m = Eigen::Vector3d(0, 0, 1);
  ASSERT_EQ(map.update({pts.data(), pts.size(), 0.0}, {&pose, 1}), MapUpdateStatus::kOk);
  const MapCounters& c = map.counters();
  EXPECT_EQ(c.points_in, 7u);
  EXPECT_EQ(c.points_nonfinite, 4u);
  EXPECT_EQ(c.points_too_close, 1u);
  EXPECT_EQ(c.points_out_of_map, 1u);
  const auto view = map.last_points();
  ASSERT_EQ(view.cls.size(), 7u);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(view.cls[i], PointClass::kInvalid) << i;
  EXPECT_EQ(view.cls[5], PointClass::kGround);
}

TEST(MapRobustness, EmptyPoseHistoryAndEmptySliceAreHandled) {
  RollingTerrainMap map(MapParams{});
  std::vector<LidarPoint> pts(3);
  EXPECT_EQ(map.update({pts.data(), pts.size(), 0.0}, {}), MapUpdateStatus::kNoPose);
  EXPECT_EQ(map.counters().updates_without_pose, 1u);
  StampedPose pose;
  EXPECT_EQ(map.update({nullptr, 0, 0.0}, {&pose, 1}), MapUpdateStatus::kOk);
  EXPECT_EQ(map.update({nullptr, 5, 0.1}, {&pose, 1}), MapUpdateStatus::kOk);
}

TEST(MapRobustness, OverCapacityAndBackwardsTimeAreCounted) {
  MapParams p;
  p.max_points = 1024;
  RollingTerrainMap map(p);
  std::vector<LidarPoint> pts(1500, LidarPoint{3, 0, -1, 0, 0, 0, 0, 0});
  StampedPose pose;
  ASSERT_EQ(map.update({pts.data(), pts.size(), 5.0}, {&pose, 1}), MapUpdateStatus::kOk);
  EXPECT_EQ(map.counters().points_over_capacity, 476u);
  ASSERT_EQ(map.update({pts.data(), 10, 1.0}, {&pose, 1}), MapUpdateStatus::kOk);
  EXPECT_EQ(map.counters().updates_time_backwards, 1u);
}

TEST(MapRobustness, PointsOutsideThePoseHistoryUseTheNearestPoseAndAreCounted) {
  RollingTerrainMap map(MapParams{});
  std::vector<LidarPoint> pts(10, LidarPoint{3, 0, -1, 0, 0.05f, 0, 0, 0});
  pts[0].time_s = 0.5f;  // past the history's end
  const std::vector<StampedPose> history = {{0.0, {}}, {0.1, {}}};
  ASSERT_EQ(map.update({pts.data(), pts.size(), 0.0}, history), MapUpdateStatus::kOk);
  EXPECT_EQ(map.counters().points_pose_clamped, 1u);
}

// A slice longer than the pose table at the configured step (1 s > 1024 x
// 0.5 ms: the step grows) with its points out of time order: every return is
// still put where the world is, with the pose at its own time.
TEST(MapRobustness, LongAndUnorderedSlicesAreDeskewedPerPoint) {
  RollingTerrainMap map(MapParams{});
  // Sensor moving at 1 m/s along x; every return is the same world point (8, 1, 0).
  std::vector<LidarPoint> pts;
  for (int k = 0; k < 200; ++k) {
    const float t = static_cast<float>((k * 37) % 200) * 0.005f;  // scrambled, [0, 1) s
    pts.push_back(LidarPoint{8.0f - t, 1.0f, -1.7f, 0, t, 0, 0, 0});
  }
  std::vector<StampedPose> history = {{0.0, {}}, {1.0, {}}};
  history[0].pose.translation_m = Eigen::Vector3d(0, 0, 1.7);
  history[1].pose.translation_m = Eigen::Vector3d(1, 0, 1.7);
  ASSERT_EQ(map.update({pts.data(), pts.size(), 0.0}, history), MapUpdateStatus::kOk);
  const auto v = map.last_points();
  ASSERT_EQ(v.x_m.size(), pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    EXPECT_NEAR(v.x_m[i] + v.origin_x_m, 8.0, 0.01) << i;
    EXPECT_NEAR(v.y_m[i] + v.origin_y_m, 1.0, 0.01) << i;
    EXPECT_NEAR(v.z_m[i] + v.origin_z_m, 0.0, 0.01) << i;
  }
  EXPECT_EQ(map.counters().points_pose_clamped, 0u);
}

}  // namespace
}  // namespace ramp::core
