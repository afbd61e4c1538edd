// Same inputs and seed -> bit-identical plan for 1, 2 and 4 threads.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "plan_test_maps.hpp"

namespace ramp::core {
namespace {

std::vector<TrajectoryPoint> plan_with(int threads, std::uint64_t seed) {
  PlannerParams p = test::test_params(1024, 3);
  p.threads = threads;
  p.seed = seed;
  const TerrainMap map = test::slope_rock_map();
  Planner planner(p, VehicleParams{}, RiskParams{});
  VehicleState s{5.0, 25.0, 0.1, 1.0, 1.2};
  for (int cycle = 0; cycle < 3; ++cycle) {
    EXPECT_EQ(planner.plan(map, s, GoalPoint{45.0, 30.0}), PlanStatus::kOk);
    s.x_m = planner.trajectory().points[1].x_m;
    s.y_m = planner.trajectory().points[1].y_m;
    s.yaw_rad = planner.trajectory().points[1].yaw_rad;
    s.v_left_mps = planner.trajectory().points[1].v_left_mps;
    s.v_right_mps = planner.trajectory().points[1].v_right_mps;
  }
  return planner.trajectory().points;
}

bool identical(const std::vector<TrajectoryPoint>& a, const std::vector<TrajectoryPoint>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::memcmp(&a[i].x_m, &b[i].x_m, sizeof(double)) != 0 ||
        std::memcmp(&a[i].y_m, &b[i].y_m, sizeof(double)) != 0 ||
        std::memcmp(&a[i].v_left_mps, &b[i].v_left_mps, sizeof(float)) != 0 ||
        std::memcmp(&a[i].v_right_mps, &b[i].v_right_mps, sizeof(float)) != 0 ||
        std::memcmp(&a[i].yaw_rad, &b[i].yaw_rad, sizeof(float)) != 0) {
      return false;
    }
  }
  return true;
}

TEST(PlannerDeterminism, BitIdenticalAcrossThreadCounts) {
  const auto one = plan_with(1, 7);
  EXPECT_TRUE(identical(one, plan_with(2, 7)));
  EXPECT_TRUE(identical(one, plan_with(4, 7)));
  EXPECT_TRUE(identical(one, plan_with(1, 7)));
}

TEST(PlannerDeterminism, SeedChangesThePlan) {
  EXPECT_FALSE(identical(plan_with(2, 7), plan_with(2, 8)));
}

}  // namespace
}  // namespace ramp::core
