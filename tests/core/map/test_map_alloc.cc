// One map update allocates nothing after the first: the counting operator new
// of ramp_rt_allocation_counter (every thread) over this test binary.
#include <gtest/gtest.h>

#include <vector>

#include "ramp/core/map/rolling_terrain_map.hpp"
#include "ramp/rt/allocation_counter.hpp"
#include "sim_lidar.hpp"

namespace ramp::core {
namespace {

void expect_no_allocation_after_first(MapMethod method) {
  MapParams p;
  p.size_m = 40.0;
  p.method = method;
  RollingTerrainMap map(p);
  test::Scene scene;
  scene.boxes.push_back({6.0, 7.0, -1.0, 1.0, -0.1, 1.0});
  test::LidarModel model;
  model.beams = 16;
  model.columns = 360;
  const auto pts =
      test::simulate_scan(scene, model, [](double) { return test::pose_xyz(0, 0, 1.7); });
  std::vector<StampedPose> history = {{0.0, test::pose_xyz(0, 0, 1.7)},
                                      {10.0, test::pose_xyz(30, 4, 1.7)}};
  TerrainMap tm;
  map.prepare(tm);
  ASSERT_EQ(map.update({pts.data(), pts.size(), 0.0}, history), MapUpdateStatus::kOk);
  const long before = static_cast<long>(rt::allocations_total());
  for (int k = 1; k < 20; ++k) {  // moving: recentring included
    const double t = 0.5 * k;
    ASSERT_EQ(map.update({pts.data(), pts.size(), t}, history), MapUpdateStatus::kOk);
    ASSERT_TRUE(map.export_to(tm));
  }
  EXPECT_EQ(static_cast<long>(rt::allocations_total()) - before, 0);
}

TEST(MapAlloc, InflationUpdateAllocatesNothingAfterTheFirst) {
  expect_no_allocation_after_first(MapMethod::kInflation);
}
TEST(MapAlloc, RaytraceUpdateAllocatesNothingAfterTheFirst) {
  expect_no_allocation_after_first(MapMethod::kRaytrace);
}

}  // namespace
}  // namespace ramp::core
