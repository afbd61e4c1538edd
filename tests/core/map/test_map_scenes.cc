// Synthetic scenes from a simulated LiDAR: what the map must get right (issue 3).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "hill_scenes.hpp"
#include "ramp/core/map/rolling_terrain_map.hpp"

namespace ramp::core {
namespace {

using namespace test_scenes;  // NOLINT: the shared scenes are this file's vocabulary

TEST(MapScenes, FlatGroundIsKnownFreeWithinRangeAndHasNoObstacles) {
  RollingTerrainMap map(small_params());
  scan_into(map, test::Scene{}, pose_xyz(0, 0, 1.7), 0.0);
  TerrainMap tm;
  map.prepare(tm);
  ASSERT_TRUE(map.export_to(tm));
  int free_in_ring = 0, ring = 0, occupied = 0;
  for (int r = 0; r < tm.height; ++r) {
    for (int c = 0; c < tm.width; ++c) {
      const double x = tm.origin_x_m + (c + 0.5) * tm.resolution_m;
      const double y = tm.origin_y_m + (r + 0.5) * tm.resolution_m;
      const double d = std::hypot(x, y);
      const CellState s = tm.state[tm.index(c, r)];
      occupied += s == CellState::kOccupied;
      // The lowest beam (-25 deg) reaches the ground at 3.65 m: the shadow ring.
      if (d > 4.2 && d < 10.0) {
        ++ring;
        free_in_ring += s == CellState::kFree;
      }
      if (d < 3.0) EXPECT_EQ(s, CellState::kUnknown) << "LiDAR shadow at " << x << "," << y;
    }
  }
  EXPECT_EQ(occupied, 0);
  EXPECT_EQ(free_in_ring, ring);
  EXPECT_EQ(map.counters().points_obstacle, 0u);
}

test::Scene hill_scene() {
  // Flat to x = 10 m, a 30 deg ramp to x = 15 m (2.89 m up), a plateau, a
  // 0.4 m rock 4 m past the crest and tall structures at 30 m that the LiDAR
  // sees from the foot of the hill (the paper's Fig. 2 scenario).
  test::Scene s;
  const double k = std::tan(30.0 * M_PI / 180.0);
  s.ground_z = [k](double x, double) { return std::clamp(x - 10.0, 0.0, 5.0) * k; };
  s.max_slope_tan = k;
  const double top = 5.0 * k;
  s.boxes.push_back({19.0, 20.0, -0.5, 0.5, top - 0.1, top + 0.4});     // the rock
  s.boxes.push_back({30.0, 31.0, -30.0, 30.0, top - 0.1, top + 12.0});  // structures
  return s;
}

TEST(MapScenes, InflationLeavesThePlateauBeyondTheCrestUnknownRaytracingClearsIt) {
  MapParams pi = small_params(MapMethod::kInflation);
  MapParams pr = small_params(MapMethod::kRaytrace);
  pi.size_m = pr.size_m = 80.0;
  RollingTerrainMap inflation(pi);
  RollingTerrainMap raytrace(pr);
  const auto scene = hill_scene();
  test::LidarModel wide;  // sees up the hill and the structures
  wide.highest_deg = 15.0;
  scan_into(inflation, scene, pose_xyz(0, 0, 1.0), 0.0, wide);
  scan_into(raytrace, scene, pose_xyz(0, 0, 1.0), 0.0, wide);
  int cells = 0, unknown_inflation = 0, free_raytrace = 0;
  for (double x = 17.0; x < 28.0; x += 0.2) {
    for (double y = -3.0; y < 3.0; y += 0.2) {
      ++cells;
      unknown_inflation += inflation.state_at(x + 0.1, y + 0.1) == CellState::kUnknown;
      free_raytrace += raytrace.state_at(x + 0.1, y + 0.1) == CellState::kFree;
    }
  }
  EXPECT_EQ(unknown_inflation, cells);
  // Not every cell: 2-D rays leave gaps between azimuth columns at range.
  EXPECT_GT(free_raytrace, cells * 3 / 4);
  // The hidden rock: raytracing calls it free, inflation does not know.
  EXPECT_EQ(raytrace.state_at(19.5, 0.1), CellState::kFree);
  EXPECT_EQ(inflation.state_at(19.5, 0.1), CellState::kUnknown);
  // The structures are seen by both.
  EXPECT_EQ(inflation.state_at(30.1, 0.1), CellState::kOccupied);
  EXPECT_EQ(raytrace.state_at(30.1, 0.1), CellState::kOccupied);
  // The ramp itself is ground, hence free, in both.
  EXPECT_EQ(inflation.state_at(12.5, 0.1), CellState::kFree);
}

TEST(MapScenes, SlopeAndAscentYawOnTheRamp) {
  RollingTerrainMap map(small_params());
  // Ramp rising towards +x, seen from the side-ish so the yaw is not trivial:
  // rotate the whole scene by 40 deg about z.
  const double yaw = 40.0 * M_PI / 180.0;
  test::Scene s;
  const double k = std::tan(30.0 * M_PI / 180.0);
  s.ground_z = [k, yaw](double x, double y) {
    const double u = std::cos(yaw) * x + std::sin(yaw) * y;  // along the ascent
    return std::clamp(u - 6.0, 0.0, 5.0) * k;
  };
  s.max_slope_tan = k;
  scan_into(map, s, pose_xyz(0, 0, 1.5), 0.0);
  TerrainMap tm;
  map.prepare(tm);
  ASSERT_TRUE(map.export_to(tm));
  int checked = 0, slope_ok = 0, yaw_ok = 0;
  for (int r = 0; r < tm.height; ++r) {
    for (int c = 0; c < tm.width; ++c) {
      const double x = tm.origin_x_m + (c + 0.5) * tm.resolution_m;
      const double y = tm.origin_y_m + (r + 0.5) * tm.resolution_m;
      const double u = std::cos(yaw) * x + std::sin(yaw) * y;
      const double v = -std::sin(yaw) * x + std::cos(yaw) * y;
      if (u < 7.0 || u > 10.0 || std::fabs(v) > 3.0) continue;  // well inside the ramp
      const float sl = tm.slope_rad[tm.index(c, r)];
      if (std::isnan(sl)) continue;
      ++checked;
      slope_ok += std::fabs(sl * 180.0 / M_PI - 30.0) <= 1.5;
      const double dyaw =
          std::remainder(tm.ascent_yaw_rad[tm.index(c, r)] - yaw, 2.0 * M_PI) * 180.0 / M_PI;
      yaw_ok += std::fabs(dyaw) <= 3.0;
    }
  }
  ASSERT_GT(checked, 100);
  EXPECT_EQ(slope_ok, checked);
  EXPECT_EQ(yaw_ok, checked);
}

TEST(MapScenes, BoxObstacleIsOccupied) {
  RollingTerrainMap map(small_params());
  test::Scene s;
  s.boxes.push_back({8.0, 9.0, -1.0, 1.0, -0.1, 1.0});
  scan_into(map, s, pose_xyz(0, 0, 1.7), 0.0);
  EXPECT_EQ(map.state_at(8.1, 0.1), CellState::kOccupied);
  EXPECT_EQ(map.state_at(8.1, -0.9), CellState::kOccupied);
  EXPECT_EQ(map.state_at(6.0, 0.1), CellState::kFree);
  EXPECT_GT(map.counters().points_obstacle, 100u);
}

TEST(MapScenes, ShadowRingIsFilledFromMemoryAfterTheRobotMoves) {
  MapParams p = small_params();
  p.memory_window_s = 0.0;  // only the current raw map: the rest is memory
  RollingTerrainMap map(p);
  RollingTerrainMap fresh(p);
  scan_into(map, test::Scene{}, pose_xyz(0, 0, 1.7), 0.0);
  scan_into(map, test::Scene{}, pose_xyz(3, 0, 1.7), 1.0);
  scan_into(fresh, test::Scene{}, pose_xyz(3, 0, 1.7), 1.0);
  // (5, 0) is 2 m from the robot now: in its shadow, seen free from (0, 0).
  EXPECT_EQ(fresh.state_at(5.1, 0.1), CellState::kUnknown);
  EXPECT_EQ(map.state_at(5.1, 0.1), CellState::kFree);
  EXPECT_EQ(map.state_at(3.1, 2.1), CellState::kFree);
}

// The lowest beam (-25 deg, 1.7 m up) meets flat ground 3.65 m away: at the
// start the disc under the robot is unknown, unless the map takes the ground the
// robot stands on as known (map.start_ground_radius_m). A box inside that disc
// is seen by the higher beams, but with no ground seen round it the classifier
// cannot call it an obstacle: its cells stay unknown, not free. Only the first
// update after construction or clear() does this.
TEST(MapScenes, StartGroundFillsTheShadowOfAStandingRobotButNotItsObstacles) {
  test::Scene s;
  s.boxes.push_back({1.6, 2.2, -0.5, 0.5, -0.1, 1.0});
  MapParams p = small_params();
  RollingTerrainMap off(p);
  scan_into(off, s, pose_xyz(0, 0, 1.7), 0.0);
  EXPECT_EQ(off.state_at(-1.1, 0.1), CellState::kUnknown);
  EXPECT_EQ(off.counters().start_ground_cells, 0u);

  p.start_ground_radius_m = 3.8;
  RollingTerrainMap map(p);
  scan_into(map, s, pose_xyz(0, 0, 1.7), 0.0);
  for (const auto& [x, y] : {std::pair{-1.1, 0.1}, {0.1, 0.1}, {0.1, -3.1}, {-2.5, 2.5}}) {
    EXPECT_EQ(map.state_at(x, y), CellState::kFree) << x << ", " << y;
  }
  EXPECT_EQ(off.state_at(1.7, 0.1), CellState::kUnknown);
  EXPECT_EQ(map.state_at(1.7, 0.1), CellState::kUnknown) << "returns there: not assumed ground";
  const std::uint64_t cells = map.counters().start_ground_cells;
  // pi 3.8^2 / 0.2^2 = 1134 cells less the box's and what the scan itself saw.
  EXPECT_GT(cells, 700u);
  EXPECT_LT(cells, 1135u);
  scan_into(map, s, pose_xyz(0, 0, 1.7), 0.5);
  EXPECT_EQ(map.counters().start_ground_cells, cells) << "only at the start";
  EXPECT_EQ(map.state_at(-1.1, 0.1), CellState::kFree) << "memory keeps it";

  // After a clear (an odometry jump) the robot stands somewhere again.
  map.clear();
  scan_into(map, test::Scene{}, pose_xyz(20, 0, 1.7), 1.0);
  EXPECT_EQ(map.state_at(19.1, 0.1), CellState::kFree);
  EXPECT_EQ(map.state_at(1.7, 0.1), CellState::kFree) << "seen as ground in the new scan";
  EXPECT_GT(map.counters().start_ground_cells, cells + 700u);
}

TEST(MapScenes, TiltedScanDoesNotForgetWhatWasKnown) {
  MapParams p = small_params();
  p.memory_window_s = 0.0;
  RollingTerrainMap map(p);
  RollingTerrainMap fresh(p);
  scan_into(map, test::Scene{}, pose_xyz(0, 0, 1.7), 0.0);
  // Nose up 20 deg (REP-103: negative pitch): the lowest beam now looks 5 deg
  // up in front, so the scan alone knows nothing ahead.
  const Pose3 tilted = pose_xyz(0.5, 0, 1.7, -20.0 * M_PI / 180.0);
  scan_into(map, test::Scene{}, tilted, 0.5);
  scan_into(fresh, test::Scene{}, tilted, 0.5);
  EXPECT_EQ(fresh.state_at(7.1, 0.1), CellState::kUnknown);
  EXPECT_EQ(map.state_at(7.1, 0.1), CellState::kFree);
}

TEST(MapScenes, DeskewPutsAMovingScanWhereTheWorldIs) {
  // 5 m/s forward during a 0.1 s turn: without deskew the box smears by 0.5 m.
  test::Scene s;
  s.boxes.push_back({8.0, 9.0, -4.0, 4.0, -0.1, 1.0});
  auto moving = [](double t) { return pose_xyz(5.0 * t, 0, 1.7); };
  const auto pts = test::simulate_scan(s, {}, moving);
  const std::vector<StampedPose> history = {{10.0, moving(0.0)}, {10.1, moving(0.1)}};
  RollingTerrainMap map(small_params());
  const ScanSlice slice{pts.data(), pts.size(), 10.0};
  ASSERT_EQ(map.update(slice, history), MapUpdateStatus::kOk);
  // No obstacle return may land in front of the box's face (x < 8 m).
  for (double y = -3.9; y < 4.0; y += 0.2) {
    EXPECT_NE(map.state_at(7.7, y), CellState::kOccupied) << y;
  }
  EXPECT_EQ(map.state_at(8.1, 0.1), CellState::kOccupied);
  EXPECT_EQ(map.counters().points_pose_clamped, 0u);
}

TEST(MapScenes, MemoryWindowAggregatesAndOccupiedClearsOnlyWhenSeenFree) {
  MapParams p = small_params();
  p.memory_window_s = 1.0;
  RollingTerrainMap map(p);
  test::Scene with_box;
  with_box.boxes.push_back({8.0, 9.0, -1.0, 1.0, -0.1, 1.0});
  scan_into(map, with_box, pose_xyz(0, 0, 1.7), 0.0);
  ASSERT_EQ(map.state_at(8.1, 0.1), CellState::kOccupied);
  // The box leaves; inside the window the occupied observation still wins.
  scan_into(map, test::Scene{}, pose_xyz(0, 0, 1.7), 0.5);
  EXPECT_EQ(map.state_at(8.1, 0.1), CellState::kOccupied);
  // Past the window, fresh ground there clears it.
  scan_into(map, test::Scene{}, pose_xyz(0, 0, 1.7), 1.6);
  EXPECT_EQ(map.state_at(8.1, 0.1), CellState::kFree);
}

TEST(MapScenes, SixteenBeamClimbOfTheThirtyDegreeHillMarksNothingOnTheSlope) {
  RollingTerrainMap map(hill_map_params());
  const auto scene = vlp16_hill(0.0);
  const double crest = kHillCrest_m;
  int ahead = 0, ahead_free = 0;
  for (int i = 0; i <= 30; ++i) {
    const double x = 9.0 + 0.5 * i;  // 5 m/s, a scan every 0.1 s
    scan_into(map, scene, on_ground(scene, x), 0.1 * i, vlp16());
    for (double u = 14.0; u < crest; u += 0.2) {
      for (double v = -3.0; v < 3.0; v += 0.2) {
        ASSERT_NE(map.state_at(u + 0.1, v + 0.1), CellState::kOccupied)
            << "slope cell " << u << "," << v << " with the robot at x = " << x;
      }
    }
    // On the slope, the stretch 2-3.4 m up it is known free (the lowest ring meets
    // the slope 3.2 m ahead; the gaps between the rings beyond are left to memory).
    if (x < 16.0) continue;
    for (double u = x + 2.0; u < std::min(x + 3.4, crest); u += 0.2) {
      ++ahead;
      ahead_free += map.state_at(u + 0.1, 0.1) == CellState::kFree;
    }
  }
  ASSERT_GT(ahead, 50);
  // Measured 99 of 110: where a ring's cell is the last one seen it is not ground.
  EXPECT_GE(ahead_free * 100, ahead * 85);
}

// Issue 12 (hill30 seeds 21 and 27): on the rounded top of the slope, a classifier
// cell whose uphill neighbour was the last ring seen (steep, but unsupported: nothing
// seen above it) got none of the slope's rise, and the slope rising across it (0.27 m,
// over the 0.25 m obstacle band) was an obstacle 3.5 m ahead and 1 m to the side:
// inside the footprint, every plan infeasible on the slope. The poses are seed 27's at
// 5.8 s: 1.55 deg off the fall line, rolled 0.8 deg, the sensor 0.98 m over the ground
// (its mount plus the wheels' height). With the sensor 0.85 m up and no roll the
// rings missed the case at every yaw tried (-4 to 4 deg). Whole scans (scan_into)
// fail the same way as the robot's slices.
TEST(MapScenes, SixteenBeamClimbInSlicesMarksNothingOnTheRoundedSlope) {
  const auto scene = vlp16_rounded_hill();
  const double crest = kHillCrest_m;
  const double roll = 0.8 * kPi / 180.0;
  for (const double yaw_deg : {-1.55, 1.55}) {
    RollingTerrainMap map(hill_map_params());
    const double yaw = yaw_deg * kPi / 180.0;
    for (int i = 0; i <= 24; ++i) {
      const double x = 17.0 + 0.3 * i;  // 3 m/s, a scan every 0.1 s, to 1.2 m before the crest
      Pose3 pose = on_ground(scene, x);
      pose.translation_m.z() += 0.13;  // on_ground() puts the sensor 0.85 m up
      pose.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())) *
                      pose.rotation *
                      Eigen::Quaterniond(Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
      scan_slices_into(map, scene, pose, 0.1 * i, vlp16());
      for (double u = 14.0; u < crest + 0.75; u += 0.2) {
        for (double v = -3.0; v < 3.0; v += 0.2) {
          ASSERT_NE(map.state_at(u + 0.1, v + 0.1), CellState::kOccupied)
              << "slope cell " << u << "," << v << " with the robot at x = " << x << ", yaw "
              << yaw_deg << " deg";
        }
      }
    }
  }
}

TEST(MapScenes, SixteenBeamSeesARockPastTheCrestOnceOverIt) {
  RollingTerrainMap map(hill_map_params());
  const auto scene = vlp16_hill(0.6);
  const double crest = kHillCrest_m;
  for (int i = 0; i <= 10; ++i) {  // over the crest to 1 m past it
    scan_into(map, scene, on_ground(scene, crest - 1.5 + 0.25 * i), 0.05 * i, vlp16());
  }
  EXPECT_EQ(map.state_at(crest + 3.1, 0.1), CellState::kOccupied);
}

// Issue 12: climbing to the crest, the first the VLP-16 sees of a boulder 3.7 m past
// it is its top, with the plateau around it out of sight. Its top rises less than
// the gentle cone allows from the crest, so it was ground: known free cells in the
// middle of unknown space, which the planner headed for. No ground support around it:
// not known free, however the scans go.
TEST(MapScenes, SixteenBeamRockTopSeenOverTheCrestIsNotKnownFree) {
  RollingTerrainMap map(hill_map_params());
  auto scene = vlp16_hill(0.0);
  const double crest = kHillCrest_m, rock_x = crest + 3.7;
  add_sphere_rock(scene, rock_x, 6.0);
  for (int i = 0; i <= 20; ++i) {  // from 4 m below the crest to 1 m past it
    const double x = crest - 4.0 + 0.25 * i;
    scan_into(map, scene, on_ground(scene, x), 0.05 * i, vlp16());
    // Cells 0.3 m from the rock's centre and closer: the ground around its base,
    // once seen, inflates 0.4 m into its 0.6 m footprint.
    for (double u = -0.3; u <= 0.3; u += 0.1) {
      for (double v = -0.3; v <= 0.3; v += 0.1) {
        if (std::hypot(u, v) > 0.3) continue;
        ASSERT_NE(map.state_at(rock_x + u, v), CellState::kFree)
            << "rock cell " << u << "," << v << " from its centre, the robot at x = " << x;
      }
    }
  }
}

// A simulator boulder (add_sphere_rock) seen by the VLP-16 from
// 8 m down to 3 m. Its flank rises like a slope: the slope's rise must not hide it.
TEST(MapScenes, SixteenBeamSeesASphereRockOnFlatGround) {
  test::Scene s;
  const double cx = 10.0;
  add_sphere_rock(s, cx, 0.0);
  RollingTerrainMap map(hill_map_params());
  for (int i = 0; i <= 10; ++i)
    scan_into(map, s, pose_xyz(2.0 + 0.5 * i, 0, 0.85), 0.1 * i, vlp16());
  int occupied = 0, cells = 0;
  for (double u = cx - 0.6; u < cx + 0.6; u += 0.2) {
    for (double v = -0.6; v < 0.6; v += 0.2) {
      ++cells;
      occupied += map.state_at(u + 0.1, v + 0.1) == CellState::kOccupied;
    }
  }
  // 13 of the 42 cells, as before the slope's rise was taken out of obstacle height
  // (the rest is the rock's top and back, unseen, and its lowest flank, ground).
  ASSERT_EQ(cells, 42);
  EXPECT_GE(occupied, 12);
  // The front of the rock, facing the robot, is occupied.
  EXPECT_EQ(map.state_at(cx - 0.55, 0.1), CellState::kOccupied);
}

}  // namespace
}  // namespace ramp::core
