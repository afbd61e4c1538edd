// The sensor's shadow (map.shadow_range_m, issue 12): unknown cells where an
// obstacle could stand unseen, for the planner's braking bound. What a crest or
// an obstacle hides is hidden; what the rings merely skip, and a slope that
// climbs on in sight, is not.
#include <gtest/gtest.h>

#include <cmath>

#include "hill_scenes.hpp"
#include "ramp/core/map/rolling_terrain_map.hpp"
#include "ramp/core/terrain_map.hpp"

namespace ramp::core {
namespace {

using namespace test_scenes;  // NOLINT: the shared scenes are this file's vocabulary

MapParams shadow_params(double range_m = 25.0) {
  MapParams p = hill_map_params();
  p.shadow_range_m = range_m;
  p.sensor_height_m = 0.85;
  return p;
}

struct Exported {
  TerrainMap map;
  explicit Exported(const RollingTerrainMap& m) {
    m.prepare(map);
    EXPECT_TRUE(m.export_to(map));
  }
  [[nodiscard]] std::size_t at(double x_m, double y_m) const {
    const auto c = static_cast<int>(std::floor((x_m - map.origin_x_m) / map.resolution_m));
    const auto r = static_cast<int>(std::floor((y_m - map.origin_y_m) / map.resolution_m));
    EXPECT_TRUE(map.contains(c, r));
    return map.index(c, r);
  }
  [[nodiscard]] bool hidden(double x_m, double y_m) const { return map.hidden[at(x_m, y_m)] != 0; }
  [[nodiscard]] CellState state(double x_m, double y_m) const { return map.state[at(x_m, y_m)]; }
  // Hidden cells from inner_m to radius_m of (x_m, y_m).
  [[nodiscard]] int hidden_within(double x_m, double y_m, double radius_m,
                                  double inner_m = 0.0) const {
    int n = 0;
    for (double u = -radius_m; u <= radius_m; u += map.resolution_m) {
      for (double v = -radius_m; v <= radius_m; v += map.resolution_m) {
        const double d = std::hypot(u, v);
        if (d <= radius_m && d >= inner_m) n += hidden(x_m + u, y_m + v);
      }
    }
    return n;
  }
};

TEST(MapShadow, RingGapsOnFlatGroundAreNotHidden) {
  RollingTerrainMap map(shadow_params());
  scan_into(map, test::Scene{}, pose_xyz(0, 0, 0.85), 0.0, vlp16());
  const Exported out(map);
  int unknown = 0;
  for (double u = 4.0; u < 20.0; u += 0.2)
    unknown += out.state(u + 0.1, 0.1) == CellState::kUnknown;
  ASSERT_GT(unknown, 20);  // the gaps between the rings are there...
  // ... and not hidden, from the lowest ring (3.2 m) out. Inside it the ground is
  // under the lowest beam: hidden from a robot that has stood there since it
  // started (start_ground_radius_m fills it; driving, memory does).
  EXPECT_EQ(out.hidden_within(0.0, 0.0, 20.0, 3.4), 0);
  EXPECT_GT(out.hidden_within(0.0, 0.0, 2.5, 1.2), 0);
}

TEST(MapShadow, ObstacleHidesWhatIsBehindIt) {
  test::Scene s;
  s.boxes.push_back({6.0, 6.4, -1.0, 1.0, 0.0, 1.5});
  RollingTerrainMap map(shadow_params());
  scan_into(map, s, pose_xyz(0, 0, 0.85), 0.0, vlp16());
  const Exported out(map);
  for (double u = 6.6; u < 9.0; u += 0.4) {
    if (out.state(u, 0.1) != CellState::kUnknown) continue;
    EXPECT_TRUE(out.hidden(u, 0.1)) << "behind the box at x = " << u;
  }
  EXPECT_EQ(out.hidden_within(-8.0, 0.0, 3.0), 0);  // nothing behind the robot
}

TEST(MapShadow, ThePlateauPastTheCrestIsHiddenFromTheSlope) {
  const auto scene = vlp16_rounded_hill();
  const double crest = kHillCrest_m;
  RollingTerrainMap map(shadow_params());
  for (int i = 0; i <= 20; ++i) {  // 3 m/s up to 1.5 m before the crest
    const double x = crest - 7.5 + 0.3 * i;
    scan_slices_into(map, scene, on_ground(scene, x), 0.1 * i, vlp16());
  }
  const Exported out(map);
  // The sensor is pitched up the slope: its lowest beam passes over the plateau.
  for (double u = crest + 0.5; u < crest + 6.0; u += 0.5) {
    ASSERT_EQ(out.state(u, 0.1), CellState::kUnknown) << u - crest << " m past the crest";
    EXPECT_TRUE(out.hidden(u, 0.1)) << u - crest << " m past the crest";
  }
  EXPECT_EQ(out.hidden_within(crest - 10.0, 0.0, 2.0), 0);  // the slope behind
}

TEST(MapShadow, TheSlopeClimbingOnAheadOfTheFootIsNotHidden) {
  const auto scene = vlp16_hill(0.0);
  RollingTerrainMap map(shadow_params());
  for (int i = 0; i <= 10; ++i) {  // 2.5 m/s on the run-up, to 2 m before the foot
    scan_slices_into(map, scene, on_ground(scene, 10.5 + 0.25 * i), 0.1 * i, vlp16());
  }
  const Exported out(map);
  int unknown = 0, hidden = 0;
  for (double u = 16.0; u < 21.0; u += 0.2) {
    unknown += out.state(u + 0.1, 0.1) == CellState::kUnknown;
    hidden += out.hidden(u + 0.1, 0.1);
  }
  ASSERT_GT(unknown, 0);
  EXPECT_EQ(hidden, 0) << "of " << unknown << " unknown cells on the slope 3-8 m ahead";
}

TEST(MapShadow, OffMarksNothing) {
  test::Scene s;
  s.boxes.push_back({6.0, 6.4, -1.0, 1.0, 0.0, 1.5});
  RollingTerrainMap map(shadow_params(0.0));
  scan_into(map, s, pose_xyz(0, 0, 0.85), 0.0, vlp16());
  const Exported out(map);
  EXPECT_EQ(out.hidden_within(0.0, 0.0, 20.0), 0);
}

}  // namespace
}  // namespace ramp::core
