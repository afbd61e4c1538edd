// The terrain as foxglove_msgs/Grid (app/dds/ros_convert.hpp): geometry, the
// two float32 fields per cell in the map's cell order, NaN kept, and a buffer
// too small refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "app/dds/ros_convert.hpp"

namespace ramp::app::dds {
namespace {

core::TerrainMap small_map() {
  core::TerrainMap m;
  m.origin_x_m = -1.4;
  m.origin_y_m = 2.0;
  m.resolution_m = 0.2;
  m.resize(3, 2);
  for (std::size_t i = 0; i + 1 < m.elevation_m.size(); ++i) {  // the last cell stays unknown
    m.elevation_m[i] = 0.5f * static_cast<float>(i);
    m.slope_rad[i] = 0.01f * static_cast<float>(i + 1);
  }
  return m;
}

float cell_field(const std::vector<std::uint8_t>& bytes, std::size_t cell, std::uint32_t offset) {
  float v = 0.0f;
  std::memcpy(&v, bytes.data() + cell * kTerrainGridCellBytes + offset, sizeof v);
  return v;
}

TEST(TerrainGrid, PacksElevationAndSlopePerCellWithTheMapsGeometry) {
  const core::TerrainMap m = small_map();
  std::vector<std::uint8_t> bytes(6 * kTerrainGridCellBytes + 5);  // larger is fine
  foxglove_msgs_msg_dds__Grid_ g{};
  ASSERT_TRUE(encode_terrain_grid(m, bytes, g));
  EXPECT_EQ(g.column_count, 3u);
  EXPECT_EQ(g.cell_stride, kTerrainGridCellBytes);
  EXPECT_EQ(g.row_stride, 3u * kTerrainGridCellBytes);
  EXPECT_EQ(g.data._length, 6u * kTerrainGridCellBytes);  // two rows
  EXPECT_DOUBLE_EQ(g.cell_size.x, 0.2);
  EXPECT_DOUBLE_EQ(g.cell_size.y, 0.2);
  EXPECT_DOUBLE_EQ(g.pose.position.x, -1.4);
  EXPECT_DOUBLE_EQ(g.pose.position.y, 2.0);
  EXPECT_DOUBLE_EQ(g.pose.orientation.w, 1.0);
  ASSERT_EQ(g.fields._length, 2u);
  for (std::uint32_t f = 0; f < 2; ++f) {
    const auto& field = g.fields._buffer[f];
    EXPECT_EQ(field.type, 7) << "FLOAT32";
    const std::vector<float>& layer = f == 0 ? m.elevation_m : m.slope_rad;
    EXPECT_STREQ(field.name, f == 0 ? "elevation_m" : "slope_rad");
    for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(cell_field(bytes, i, field.offset), layer[i]);
    EXPECT_TRUE(std::isnan(cell_field(bytes, 5, field.offset))) << "no ground stays NaN";
  }
}

TEST(TerrainGrid, RefusesABufferSmallerThanTheMap) {
  const core::TerrainMap m = small_map();
  std::vector<std::uint8_t> bytes(6 * kTerrainGridCellBytes - 1);
  foxglove_msgs_msg_dds__Grid_ g{};
  EXPECT_FALSE(encode_terrain_grid(m, bytes, g));
}

}  // namespace
}  // namespace ramp::app::dds
