// The wheels' braking limits (docs/planner.md "Braking"): slowing down at
// vehicle.max_wheel_decel_mps2, speeding up at max_wheel_accel_mps2, and
// driving down a slope at max_downhill_decel_mps2, for every pipeline.
#include <gtest/gtest.h>

#include <numbers>
#include <vector>

#include "plan_test_maps.hpp"

namespace ramp::core {
namespace {

// A 40 m x 20 m known field at 0.1 m; the robot's centre on a cell centre at
// (20.05, 10.05). No footprint: the centre itself must stay off blocked cells.
struct Field {
  PlannerParams params = test::test_params(64);
  VehicleParams vehicle;
  RiskParams risk;
  TerrainMap map = test::flat_map(400, 200, 0.1, CellState::kFree);

  Field() {
    params.horizon_s = 2.0;  // 40 steps
    params.footprint_radius_m = 0.0;
    vehicle.max_wheel_accel_mps2 = 3.0;
  }
  // A wall across the field: the cells whose centres lie in [from_m, to_m).
  void wall(double from_m, double to_m) {
    test::paint(
        map, [=](double x, double) { return x >= from_m && x < to_m; }, CellState::kOccupied);
  }
  // The whole field a 20 deg slope rising towards +x.
  void slope() {
    test::paint_slope(
        map, [](double, double) { return true; }, 20.0 * test::kDeg, 0.0);
  }
  // From v0 on both wheels, both commanded to `command` for the whole horizon.
  RolloutCost run(double v0, double command, double yaw = 0.0) {
    Planner planner(params, vehicle, risk);
    std::vector<float> u(planner.steps(), static_cast<float>(command));
    return planner.evaluate(map, VehicleState{20.05, 10.05, yaw, v0, v0}, GoalPoint{39.0, 10.0},
                            u.data(), u.data());
  }
};

// From 3 m/s with the wheels told to stop: 9 / 6 = 1.5 m at 3 m/s^2, 0.9 m at
// 5 (the rollout brakes a step at a time: 0.15 or 0.25 m/s a step). The wall's
// cells start 1.2 m ahead of the centre's.
TEST(Braking, TheWheelsStopAtTheBrakingLimit) {
  Field f;
  f.wall(21.25, 23.0);
  EXPECT_NE(f.run(3.0, 0.0).violations & kViolationBlocked, 0u);
  f.vehicle.max_wheel_decel_mps2 = 5.0;
  EXPECT_TRUE(f.run(3.0, 0.0).feasible());
}

// Speeding up is the acceleration limit whatever the braking limit: the same
// rollout from rest to 3 m/s costs the same.
TEST(Braking, SpeedingUpStaysAtTheAccelerationLimit) {
  Field f;
  const float one_limit = f.run(0.0, 3.0).total;
  f.vehicle.max_wheel_decel_mps2 = 5.0;
  EXPECT_EQ(f.run(0.0, 3.0).total, one_limit);
  // Reversing out of forward motion brakes to zero, then speeds up backwards.
  EXPECT_TRUE(f.run(1.0, -1.0).feasible());
}

// The stop constraint's braking path is the braking limit's: at 3 m/s, held,
// the robot (at 26.05 m after 2 s) can stop short of a wall whose cells start
// at 29.55 m only where it brakes at 5 m/s^2: with 0.8 s of reaction, 2.4 +
// 0.9 m against 2.4 + 1.5 m.
TEST(Braking, TheStopConstraintBrakesAtTheBrakingLimit) {
  Field f;
  f.params.stop_reaction_s = 0.8;
  f.wall(29.55, 31.0);
  EXPECT_NE(f.run(3.0, 3.0).violations & kViolationNoStop, 0u);
  f.vehicle.max_wheel_decel_mps2 = 5.0;
  EXPECT_TRUE(f.run(3.0, 3.0).feasible());
}

// Down a slope the drives also hold the body: backing down at 1.5 m/s, told to
// stop, the robot needs 2.25 / 2 = 1.125 m at 1 m/s^2 and 0.225 m at 5. A wall
// whose cells end 0.55 m behind its centre is met only at the downhill
// limit; the same wall 0.6 m ahead, driving up, is not (uphill brakes at 5). Facing down the
// slope and driving forward is descending too. P1-P3 (no risk constraints)
// brake so as well: it is the platform's limit, not RAMP's.
TEST(Braking, DownASlopeTheDownhillLimitApplies) {
  for (const bool risk_constraints : {true, false}) {
    SCOPED_TRACE(risk_constraints ? "risk constraints" : "none");
    // The slope, braking at 5 on the level and uphill, and a wall.
    const auto field = [&](double downhill_mps2, double wall_from_m, double wall_to_m) {
      Field f;
      f.params.risk_constraints = risk_constraints;
      f.slope();
      f.vehicle.max_wheel_decel_mps2 = 5.0;
      f.vehicle.max_downhill_decel_mps2 = downhill_mps2;
      f.wall(wall_from_m, wall_to_m);
      return f;
    };
    EXPECT_TRUE(field(0.0, 18.0, 19.5).run(-1.5, 0.0).feasible());  // backing, one limit
    EXPECT_NE(field(1.0, 18.0, 19.5).run(-1.5, 0.0).violations & kViolationBlocked, 0u);
    EXPECT_TRUE(field(1.0, 20.65, 22.0).run(1.5, 0.0).feasible());  // driving up
    // Facing down the slope, driving forward.
    EXPECT_NE(field(1.0, 18.0, 19.5).run(1.5, 0.0, std::numbers::pi).violations & kViolationBlocked,
              0u);
  }
}

}  // namespace
}  // namespace ramp::core
