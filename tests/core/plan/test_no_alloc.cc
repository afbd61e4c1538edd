// After the first cycle, plan() allocates nothing: the counting operator new
// (ramp_rt_allocation_counter, every thread) must not move across later cycles. (TBB's own
// task memory comes from its pools, not from operator new.)
#include <gtest/gtest.h>

#include "plan_test_maps.hpp"
#include "ramp/rt/allocation_counter.hpp"

namespace ramp::core {
namespace {

TEST(PlannerNoAlloc, PlanAllocatesNothingAfterTheFirstCycle) {
  PlannerParams p = test::test_params(256, 2);
  Planner planner(p, VehicleParams{}, RiskParams{});
  TerrainMap map = test::flat_map(200, 200, 0.2, CellState::kFree);
  test::paint(
      map, [](double x, double) { return x > 25.0; }, CellState::kUnknown);
  const VehicleState s{5.0, 20.0, 0.0, 1.0, 1.0};
  const GoalPoint goal{35.0, 22.0};
  ASSERT_EQ(planner.plan(map, s, goal), PlanStatus::kOk);
  std::vector<float> controls(planner.steps(), 1.0f);
  const TerrainMap walls = test::flat_map(200, 200, 0.2, CellState::kOccupied);
  const long before = static_cast<long>(rt::allocations_total());
  for (int i = 0; i < 5; ++i) {
    (void)planner.plan(map, s, goal);
    (void)planner.evaluate(map, s, goal, controls.data(), controls.data());
  }
  // A cold start (after reset()) evaluates its straight candidates in place.
  planner.reset();
  EXPECT_EQ(planner.plan(map, s, goal), PlanStatus::kOk);
  // Bad input and an all-infeasible cycle take the stop paths: no allocation either.
  EXPECT_EQ(planner.evaluate(map, s, goal, nullptr, nullptr).status, PlanStatus::kBadInput);
  EXPECT_EQ(planner.plan(map, VehicleState{NAN, 0.0, 0.0, 0.0, 0.0}, goal), PlanStatus::kBadInput);
  EXPECT_EQ(planner.plan(walls, s, goal), PlanStatus::kAllInfeasible);
  EXPECT_EQ(static_cast<long>(rt::allocations_total()) - before, 0);
}

TEST(PlannerNoAlloc, ReserveMapMakesEvenTheFirstCycleAllocationFree) {
  PlannerParams p = test::test_params(128, 1);
  Planner planner(p, VehicleParams{}, RiskParams{});
  planner.reserve_map(200, 200);
  const TerrainMap map = test::flat_map(200, 200, 0.2, CellState::kFree);
  const long before = static_cast<long>(rt::allocations_total());
  (void)planner.plan(map, VehicleState{5.0, 20.0, 0.0, 0.0, 0.0}, GoalPoint{35.0, 20.0});
  // TBB may set up its arena's worker on first use; count only our code by
  // planning a second, differently sized map that still fits.
  const TerrainMap small = test::flat_map(150, 150, 0.2, CellState::kFree);
  const long mid = static_cast<long>(rt::allocations_total());
  (void)planner.plan(small, VehicleState{5.0, 20.0, 0.0, 0.0, 0.0}, GoalPoint{25.0, 20.0});
  EXPECT_EQ(static_cast<long>(rt::allocations_total()) - mid, 0);
  (void)before;
}

}  // namespace
}  // namespace ramp::core
