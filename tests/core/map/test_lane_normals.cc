// The terrain layers' block stage on its own (core/src/map/lane_normals.hpp):
// the moments of cells on a plane give that plane's normal, slope and ascent
// yaw in every lane; too few cells or collinear ones give no normal.
#include <gtest/gtest.h>

#include <cmath>

#include "lane_normals.hpp"

namespace ramp::core {
namespace {

// Moments as RollingTerrainMap::block_moments sums them: weight, then
// x, y, z, xx, xy, xz, yy, yz, zz, with z relative to the centre cell's.
void add_cell(float (&sum)[10][kNormalLanes], int lane, float x, float y, float z) {
  const float v[10] = {1.0f, x, y, z, x * x, x * y, x * z, y * y, y * z, z * z};
  for (int k = 0; k < 10; ++k) sum[k][lane] += v[k];
}

TEST(LaneNormals, PlanesGiveTheirNormalSlopeAndAscentYaw) {
  alignas(64) float sum[10][kNormalLanes] = {};
  const float res_m = 0.2f;
  auto grade_x = [](int lane) { return 0.04f * static_cast<float>(lane); };
  auto grade_y = [](int lane) { return -0.025f * static_cast<float>(lane % 7); };
  // Lanes 0..13: a 5 x 5 patch on z = gx x + gy y; lane 14: 2 cells; lane 15: a line.
  for (int lane = 0; lane < 14; ++lane) {
    for (int dy = -2; dy <= 2; ++dy) {
      for (int dx = -2; dx <= 2; ++dx) {
        const float x = dx * res_m, y = dy * res_m;
        add_cell(sum, lane, x, y, grade_x(lane) * x + grade_y(lane) * y);
      }
    }
  }
  add_cell(sum, 14, 0.0f, 0.0f, 0.0f);
  add_cell(sum, 14, res_m, 0.0f, 0.1f);
  for (int dx = -2; dx <= 2; ++dx) add_cell(sum, 15, dx * res_m, 0.0f, 0.1f * dx);

  BlockNormals out;
  lane_normals(sum, 3.0f, out);
  for (int lane = 0; lane < 14; ++lane) {
    SCOPED_TRACE(lane);
    const float gx = grade_x(lane), gy = grade_y(lane);
    const float norm = std::sqrt(gx * gx + gy * gy + 1.0f);
    ASSERT_EQ(out.good[lane], 1);
    EXPECT_NEAR(out.nx[lane], -gx / norm, 1e-5f);
    EXPECT_NEAR(out.ny[lane], -gy / norm, 1e-5f);
    EXPECT_NEAR(out.nz[lane], 1.0f / norm, 1e-5f);
    EXPECT_NEAR(out.slope[lane], std::atan(std::hypot(gx, gy)), 1e-5f);
    if (lane > 0) EXPECT_NEAR(out.yaw[lane], std::atan2(gy, gx), 1e-5f);  // uphill
  }
  EXPECT_EQ(out.good[14], 0);  // fewer cells than min_cells
  EXPECT_EQ(out.good[15], 0);  // collinear: no plane
}

TEST(LaneNormals, FastMathMatchesTheLibraryOnItsRange) {
  for (int i = 0; i <= 1000; ++i) {
    const float a = static_cast<float>(i) / 1000.0f;
    EXPECT_NEAR(atan_unit(a), std::atan(a), 2e-7f) << a;
    EXPECT_NEAR(rsqrt_unit(1.0f + 3.0f * a), 1.0f / std::sqrt(1.0f + 3.0f * a), 1e-6f) << a;
  }
  for (int k = 0; k < 16; ++k) {
    const float angle = -3.0f + 0.4f * static_cast<float>(k);
    const float y = std::sin(angle) * 2.5f, x = std::cos(angle) * 2.5f;
    EXPECT_NEAR(atan2_fast(y, x), std::atan2(y, x), 1e-6f) << angle;
    EXPECT_NEAR(hypot_fast(x, y), 2.5f, 1e-6f) << angle;
  }
}

}  // namespace
}  // namespace ramp::core
