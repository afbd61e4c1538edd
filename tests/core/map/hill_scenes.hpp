// Scenes shared by the map tests: the simulated VLP-16 on the paper's 30 deg
// hill (sharp or rounded as in ramp-sim), the simulator's boulders, and how a
// scan (whole, or in the driver's four slices) goes into the map.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "ramp/core/map/rolling_terrain_map.hpp"
#include "sim_lidar.hpp"

namespace ramp::core::test_scenes {

using test::pose_xyz;
inline constexpr double kPi = std::numbers::pi;

inline MapParams small_params(MapMethod method = MapMethod::kInflation) {
  MapParams p;
  p.size_m = 60.0;
  p.method = method;
  return p;
}

// One static scan at `pose` into `map`, stamped t.
inline void scan_into(RollingTerrainMap& map, const test::Scene& scene, const Pose3& pose, double t,
                      const test::LidarModel& model = {}) {
  const auto pts = test::simulate_scan(scene, model, [&](double) { return pose; });
  const StampedPose sp{t, pose};
  const ScanSlice slice{pts.data(), pts.size(), t};
  ASSERT_EQ(map.update(slice, {&sp, 1}), MapUpdateStatus::kOk);
}

// The paper's hill as the simulator's Warthog meets it: a level VLP-16 (16 beams,
// -15..+15 deg) 0.85 m over the ground, driving at 5 m/s from the run-up onto
// a 30 deg, 6 m slope, the body pitched with the ground. The rings fall on the
// slope about a classifier cell apart. Before, the foot and crest cells (slope on
// one side only) and the cells of the last rings seen put the slope's own rise in
// the obstacle band: occupied lines across the slope that stopped every plan.
inline const double kHillCrest_m = 15.0 + 6.0 / std::tan(30.0 * M_PI / 180.0);

inline test::Scene vlp16_hill(double rock_height_m) {
  test::Scene s;
  const double k = std::tan(30.0 * M_PI / 180.0);
  s.ground_z = [k](double x, double) { return std::clamp((x - 15.0) * k, 0.0, 6.0); };
  s.max_slope_tan = k;
  const double crest = kHillCrest_m;
  if (rock_height_m > 0.0)
    s.boxes.push_back({crest + 3.0, crest + 3.8, -0.4, 0.4, 5.9, 6.0 + rock_height_m});
  return s;
}

inline Pose3 on_ground(const test::Scene& s, double x) {
  const double pitch = -std::atan2(s.ground_z(x + 0.5, 0) - s.ground_z(x - 0.5, 0), 1.0);
  return pose_xyz(x, 0, s.ground_z(x, 0) + 0.85, pitch);
}

inline MapParams hill_map_params() {
  MapParams p = small_params();
  p.size_m = 80.0;
  return p;
}

inline test::LidarModel vlp16() {
  test::LidarModel m;
  m.beams = 16;
  m.lowest_deg = -15.0;
  m.highest_deg = 15.0;
  m.columns = 1800;
  m.max_range_m = 100.0;
  return m;
}

// The simulator's hill30: foot and crest rounded over 1.5 m, the linear profile
// averaged over that width as app/sim/world.cc does (here in closed form).
inline test::Scene vlp16_rounded_hill() {
  test::Scene s;
  const double k = std::tan(30.0 * kPi / 180.0), half = 0.75, top = 15.0 + 6.0 / k;
  auto integral = [k, top](double x) {  // of the linear profile, from 0 to x
    if (x <= 15.0) return 0.0;
    if (x <= top) return 0.5 * k * (x - 15.0) * (x - 15.0);
    return 0.5 * k * (top - 15.0) * (top - 15.0) + 6.0 * (x - top);
  };
  s.ground_z = [integral, half](double x, double) {
    return (integral(x + half) - integral(x - half)) / (2.0 * half);
  };
  s.max_slope_tan = k;
  return s;
}

// One static scan at `pose` into `map` as the robot's driver cuts it: four 90 deg
// slices (lidar.slice_deg), one update each, with a slice edge straight ahead.
inline void scan_slices_into(RollingTerrainMap& map, const test::Scene& scene, const Pose3& pose,
                             double t, const test::LidarModel& model) {
  const auto pts = test::simulate_scan(scene, model, [&](double) { return pose; });
  std::vector<LidarPoint> quadrant[4];
  for (const LidarPoint& p : pts) {
    const double az = std::atan2(p.y_m, p.x_m) + (p.y_m < 0.0f ? 2.0 * kPi : 0.0);
    quadrant[std::min(3, static_cast<int>(az / (0.5 * kPi)))].push_back(p);
  }
  for (int q = 0; q < 4; ++q) {
    const ScanSlice slice{quadrant[q].data(), quadrant[q].size(), t + 0.025 * q};
    const StampedPose sq{t + 0.025 * q, pose};
    ASSERT_EQ(map.update(slice, {&sq, 1}), MapUpdateStatus::kOk);
  }
}

// A simulator boulder (sphere of radius 0.7 m, centre 0.35 m above the ground, in
// 0.1 m layers of boxes) standing at (x, 0) on ground of height z0.
inline void add_sphere_rock(test::Scene& s, double x, double z0) {
  const double r = 0.7, cz = 0.35;
  for (double z = 0.0; z < cz + r; z += 0.1) {
    const double zm = std::fabs(z + 0.05 - cz);
    const double w = std::sqrt(std::max(0.0, r * r - zm * zm));
    s.boxes.push_back({x - w, x + w, -w, w, z0 + z - 0.01, z0 + z + 0.1});
  }
}

}  // namespace ramp::core::test_scenes
