// One map update allocates nothing after the first: a global operator new
// counter over this test binary.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "ramp/core/map/rolling_terrain_map.hpp"
#include "sim_lidar.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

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
  const long before = g_allocations.load();
  for (int k = 1; k < 20; ++k) {  // moving: recentring included
    const double t = 0.5 * k;
    ASSERT_EQ(map.update({pts.data(), pts.size(), t}, history), MapUpdateStatus::kOk);
    ASSERT_TRUE(map.export_to(tm));
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
}

TEST(MapAlloc, InflationUpdateAllocatesNothingAfterTheFirst) {
  expect_no_allocation_after_first(MapMethod::kInflation);
}
TEST(MapAlloc, RaytraceUpdateAllocatesNothingAfterTheFirst) {
  expect_no_allocation_after_first(MapMethod::kRaytrace);
}

}  // namespace
}  // namespace ramp::core
