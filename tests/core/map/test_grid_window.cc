#include <gtest/gtest.h>

#include "ramp/core/map/grid_window.hpp"
#include "ramp/core/map/rolling_terrain_map.hpp"

namespace ramp::core {
namespace {

TEST(GridWindow, WrapsNegativeCellsAndChecksBounds) {
  GridWindow w(10, 0.5);
  w.set_origin(-5, 7);
  EXPECT_EQ(w.wrap(-1), 9);
  EXPECT_EQ(w.wrap(-10), 0);
  EXPECT_EQ(w.wrap(23), 3);
  EXPECT_TRUE(w.contains(-5, 7));
  EXPECT_TRUE(w.contains(4, 16));
  EXPECT_FALSE(w.contains(5, 16));
  EXPECT_FALSE(w.contains(-6, 7));
  EXPECT_EQ(w.col_of(-0.01), -1);
  EXPECT_EQ(w.col_of(0.49), 0);
}

TEST(RollingTerrainMap, MovingTheWindowKeepsWhatStaysAndClearsWhatEnters) {
  MapParams p;
  p.size_m = 20.0;
  p.resolution_m = 0.5;
  RollingTerrainMap map(p);
  // A flat patch of ground returns around (0, 0), sensor 1 m up.
  std::vector<LidarPoint> pts;
  for (float x = -3.0f; x <= 3.0f; x += 0.25f) {
    for (float y = -3.0f; y <= 3.0f; y += 0.25f) {
      if (x * x + y * y > 2.0f) pts.push_back({x, y, -1.0f, 0, 0, 0, 0, 0});
    }
  }
  StampedPose pose;
  pose.pose.translation_m = Eigen::Vector3d(0, 0, 1);
  ASSERT_EQ(map.update({pts.data(), pts.size(), 0.0}, {&pose, 1}), MapUpdateStatus::kOk);
  EXPECT_EQ(map.state_at(2.1, 0.1), CellState::kFree);
  // Move 7 m: the cell at (2, 0) is still inside, (-9, 0) left and came back as new.
  map.recentre(7.0, 0.0);
  EXPECT_EQ(map.state_at(2.1, 0.1), CellState::kFree);
  EXPECT_EQ(map.state_at(-9.0, 0.1), CellState::kUnknown);
  TerrainMap tm;
  map.prepare(tm);
  ASSERT_TRUE(map.export_to(tm));
  EXPECT_DOUBLE_EQ(tm.origin_x_m, -3.0);
  const int c = static_cast<int>((2.1 - tm.origin_x_m) / tm.resolution_m);
  const int r = static_cast<int>((0.1 - tm.origin_y_m) / tm.resolution_m);
  EXPECT_EQ(tm.state[tm.index(c, r)], CellState::kFree);
  EXPECT_NEAR(tm.elevation_m[tm.index(c, r)], 0.0f, 1e-3f);
  // Wrap-around: a cell that entered at the far side is unknown, not the old one.
  map.recentre(17.0, 0.0);
  EXPECT_EQ(map.state_at(2.1, 0.1), CellState::kUnknown);
  map.recentre(0.0, 0.0);
  EXPECT_EQ(map.state_at(2.1, 0.1), CellState::kUnknown);
}

TEST(RollingTerrainMap, ExportRefusesAnUnpreparedMap) {
  RollingTerrainMap map(MapParams{});
  TerrainMap tm;
  EXPECT_FALSE(map.export_to(tm));
}

TEST(RollingTerrainMap, RejectsBadParameters) {
  MapParams p;
  p.resolution_m = 0.0;
  EXPECT_THROW(RollingTerrainMap{p}, std::invalid_argument);
  p = MapParams{};
  p.ground.obstacle_max_height_m = 0.1;
  p.ground.obstacle_min_height_m = 0.2;
  EXPECT_THROW(RollingTerrainMap{p}, std::invalid_argument);
}

}  // namespace
}  // namespace ramp::core
