// The terrain kinds (terrain.kind): each generator's geometry against its
// definition, the shipped profile worlds unchanged, the real RELLIS-3D scan
// rasterised to a ground the vehicle can drive (skipped without ../shared),
// and the configuration-time errors a bad terrain gives.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "app/config/settings.hpp"
#include "app/sim/terrain_rough.hpp"
#include "app/sim/terrain_scan.hpp"
#include "app/sim/world.hpp"
#include "shared_data.hpp"
#include "sim_fixture.hpp"

namespace ramp::sim {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr const char* kRellisBin = "data/ground/rellis3d/000001.bin";

std::uint64_t fnv1a(std::uint64_t h, const void* p, std::size_t n) {
  const auto* b = static_cast<const unsigned char*>(p);
  for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 0x100000001B3ull;
  return h;
}
constexpr std::uint64_t kFnvBasis = 0xcbf29ce484222325ull;

std::uint64_t ground_digest(const Heightfield& g) {
  std::uint64_t h = kFnvBasis;
  h = fnv1a(h, &g.cols, sizeof g.cols);
  h = fnv1a(h, &g.rows, sizeof g.rows);
  h = fnv1a(h, &g.x0_m, sizeof g.x0_m);
  h = fnv1a(h, &g.y0_m, sizeof g.y0_m);
  h = fnv1a(h, &g.resolution_m, sizeof g.resolution_m);
  return fnv1a(h, g.z_m.data(), g.z_m.size() * sizeof(float));
}

std::uint64_t obstacle_digest(const std::vector<Obstacle>& obstacles) {
  std::uint64_t h = kFnvBasis;
  for (const Obstacle& o : obstacles) {
    h = fnv1a(h, o.center_m.data(), 3 * sizeof(double));
    h = fnv1a(h, o.half_m.data(), 3 * sizeof(double));
  }
  return h;
}

// hill30 with its terrain replaced by one kind on flat ground, no obstacles.
Scenario flat_of_kind(TerrainKind kind) {
  Scenario s = test::flat_ground();
  s.terrain.kind = kind;
  return s;
}

// Steepest rise between neighbouring samples, degrees.
double max_sample_slope_deg(const Heightfield& g) {
  double worst = 0.0;
  for (int r = 0; r < g.rows; ++r) {
    for (int c = 0; c < g.cols; ++c) {
      if (c + 1 < g.cols) worst = std::max(worst, std::abs(double{g.at(c + 1, r)} - g.at(c, r)));
      if (r + 1 < g.rows) worst = std::max(worst, std::abs(double{g.at(c, r + 1)} - g.at(c, r)));
    }
  }
  return std::atan(worst / g.resolution_m) / kDegToRad;
}

bool all_finite(const Heightfield& g) {
  return std::all_of(g.z_m.begin(), g.z_m.end(), [](float z) { return std::isfinite(z); });
}

// Digests of the shipped scenarios' worlds (seed 1), taken at 233ad24 before
// the terrain kinds: the profile kind must keep building them bit for bit.
// The same with clang at -O3 -march=native and at -O1 under ASan/UBSan; a
// compiler that contracts the profile's arithmetic differently could move a
// last bit, and then ProfileIsTheClosedForm says whether the geometry moved.
TEST(TerrainKinds, ShippedProfileWorldsUnchanged) {
  struct Expected {
    const char* name;
    std::uint64_t ground, obstacles;
  };
  for (const Expected& e :
       {Expected{"hill30", 0x1db9dd519d996902ull, 0xf048c483f0a59dabull},
        Expected{"gentle10", 0x8ed2c87a6696a223ull, 0xcbf29ce484222325ull},
        Expected{"husky-hill30", 0x93527330b2ce5e66ull, 0x411a2ba4564fc776ull},
        Expected{"warthog-cones25", 0xf432b5f931ed78c6ull, 0x0683099478f9acdaull}}) {
    const Scenario s = test::shipped(e.name);
    EXPECT_EQ(s.terrain.kind, TerrainKind::kProfile) << e.name;
    const World w = build_world(s, 1, RAMP_SOURCE_DIR);
    EXPECT_EQ(ground_digest(w.ground), e.ground) << e.name;
    EXPECT_EQ(obstacle_digest(w.obstacles), e.obstacles) << e.name;
  }
}

// The box-filtered profile in closed form: linear away from the foot and the
// crest, a parabola over the rounding (a ramp averaged over a window).
TEST(TerrainKinds, ProfileIsTheClosedForm) {
  const Scenario s = test::shipped("hill30");
  const TerrainParams& t = s.terrain;
  const World w = build_world(s, 1);
  const double grade = std::tan(t.slope_deg * kDegToRad), e = t.edge_round_m;
  const double foot = t.runup_m, crest = crest_x_m(t);
  const auto ramp = [&](double d) {  // averaged ramp at d from its kink
    if (d <= -e / 2) return 0.0;
    if (d >= e / 2) return d * grade;
    return grade * (d + e / 2) * (d + e / 2) / (2 * e);
  };
  for (double x = -10.0; x <= terrain_end_x_m(t); x += 0.25) {
    const double z = ramp(x - foot) - ramp(x - crest);
    EXPECT_NEAR(w.ground.height_m(x, 7.0), z, 2e-3) << "x " << x;
  }
  EXPECT_EQ(w.ground.cols, static_cast<int>(std::ceil((10.0 + terrain_end_x_m(t)) / 0.25)) + 1);
}

TEST(TerrainKinds, SideSlopeRisesAlongYAtItsAngle) {
  Scenario s = test::shipped("sideslope18");
  const World w = build_world(s, 1);
  const double want = std::tan(s.terrain.cross_slope_deg * kDegToRad);
  for (const double x : {-5.0, 10.0, 30.0}) {
    for (const double y : {-10.0, 0.0, 10.0}) {
      EXPECT_NEAR((w.ground.height_m(x, y + 1.0) - w.ground.height_m(x, y - 1.0)) / 2.0, want,
                  1e-4);
    }
    EXPECT_NEAR(w.ground.height_m(x + 1.0, 5.0) - w.ground.height_m(x - 1.0, 5.0), 0.0, 1e-5);
  }
  // A side slope on a hill: the two add.
  s.terrain.hill_height_m = 3.0;
  const World hill = build_world(s, 1);
  EXPECT_NEAR(hill.ground.height_m(40.0, 4.0), 3.0 + 4.0 * want, 1e-4);
}

TEST(TerrainKinds, DitchHasItsDepthAndWallSlope) {
  const Scenario s = test::shipped("ditch");
  const TerrainParams& t = s.terrain;
  const World w = build_world(s, 1);
  EXPECT_NEAR(w.ground.height_m(t.ditch_x_m, 3.0), -t.ditch_depth_m, 1e-5);
  EXPECT_NEAR(w.ground.height_m(t.ditch_x_m - 6.0, 0.0), 0.0, 1e-6);
  EXPECT_NEAR(w.ground.height_m(t.ditch_x_m + 6.0, 0.0), 0.0, 1e-6);
  EXPECT_NEAR(w.ground.min_z_m, -t.ditch_depth_m, 1e-5);
  // Each wall between the samples clear of the rounding at its corner and
  // its rim: the wall's own slope.
  const double wall = std::tan(t.ditch_wall_deg * kDegToRad);
  const double near = t.ditch_width_m / 2 + t.edge_round_m / 2;
  const double far = t.ditch_width_m / 2 + t.ditch_depth_m / wall - t.edge_round_m / 2;
  const Heightfield& g = w.ground;
  for (const double side : {-1.0, 1.0}) {
    int first = -1, last = -1;
    for (int c = 0; c < g.cols; ++c) {
      const double d = side * (g.x0_m + c * g.resolution_m - t.ditch_x_m);
      if (d >= near && d <= far) {
        if (first < 0) first = c;
        last = c;
      }
    }
    ASSERT_GT(last, first) << "no two samples on the wall";
    EXPECT_NEAR(side * (g.at(last, 40) - g.at(first, 40)) / ((last - first) * g.resolution_m), wall,
                1e-5);
  }
  EXPECT_EQ(feature_x_m(t), t.ditch_x_m);
  for (const Obstacle& o : w.obstacles) {
    EXPECT_GE(o.center_m.x(), t.ditch_x_m + s.rocks.from_crest_m);
    EXPECT_LE(o.center_m.x(), t.ditch_x_m + s.rocks.to_crest_m);
  }
}

TEST(TerrainKinds, SaddlesLowestCrossingIsOnTheRoute) {
  const Scenario s = test::shipped("saddle");
  const TerrainParams& t = s.terrain;
  const World w = build_world(s, 1);
  const double pass = t.hill_height_m - t.saddle_drop_m;
  const double top_x = crest_x_m(t) + t.plateau_m / 2;
  // Across the ridge's top: lowest at the route, the hills either side.
  double lowest = 1e9, lowest_y = 1e9;
  for (double y = -t.width_m / 2; y <= t.width_m / 2; y += 0.25) {
    const double z = w.ground.height_m(top_x, y);
    if (z < lowest - 1e-9) {
      lowest = z;
      lowest_y = y;
    }
  }
  EXPECT_NEAR(lowest, pass, 1e-4);
  EXPECT_LE(std::abs(lowest_y), t.saddle_gap_m / 2);
  EXPECT_NEAR(w.ground.height_m(top_x, 15.0), t.hill_height_m, 1e-4);
  EXPECT_NEAR(w.ground.height_m(top_x, -15.0), t.hill_height_m, 1e-4);
  // Along the route: up to the pass and down again, never above it.
  double highest = -1e9;
  for (double x = -10.0; x <= terrain_end_x_m(t); x += 0.25) {
    highest = std::max(highest, w.ground.height_m(x, 0.0));
  }
  EXPECT_NEAR(highest, pass, 1e-4);
  EXPECT_NEAR(w.ground.height_m(0.0, 0.0), 0.0, 1e-6);
  EXPECT_NEAR(w.ground.height_m(hill_end_x_m(t) + 2.0, 0.0), 0.0, 1e-6);
  EXPECT_NEAR(w.ground.height_m(hill_end_x_m(t) + 2.0, 15.0), 0.0, 1e-6);
  EXPECT_GT(terrain_end_x_m(t), plateau_end_x_m(t) + slope_length_m(t));
}

TEST(TerrainKinds, RoughIsBoundedAndFromTheSeed) {
  Scenario s = test::shipped("rough");
  const TerrainParams& t = s.terrain;
  const World a = build_world(s, 7), b = build_world(s, 7), c = build_world(s, 8);
  EXPECT_EQ(a.ground.z_m, b.ground.z_m);
  EXPECT_NE(a.ground.z_m, c.ground.z_m);
  Scenario hill = s;
  hill.terrain.kind = TerrainKind::kProfile;
  const World smooth = build_world(hill, 7);
  ASSERT_EQ(smooth.ground.z_m.size(), a.ground.z_m.size());
  double biggest = 0.0;
  for (std::size_t i = 0; i < a.ground.z_m.size(); ++i) {
    biggest =
        std::max(biggest, std::abs(static_cast<double>(a.ground.z_m[i] - smooth.ground.z_m[i])));
  }
  EXPECT_LE(biggest, t.rough_amplitude_m + 1e-5);
  EXPECT_GT(biggest, 0.3 * t.rough_amplitude_m);  // it is rough
  // The rocks of a seed stay where they were: the noise has its own stream.
  ASSERT_EQ(a.obstacles.size(), smooth.obstacles.size());
  for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
    EXPECT_EQ(a.obstacles[i].center_m.head<2>(), smooth.obstacles[i].center_m.head<2>());
  }
  // Start sample: the hill (0 there) plus the noise of the seed.
  const RoughNoise noise(t, rough_seed(7));
  EXPECT_NEAR(a.ground.height_m(0.0, 0.0), noise(0.0, 0.0), 1e-5);
  EXPECT_LT(max_sample_slope_deg(a.ground), 30.0);
}

TEST(TerrainKinds, EveryKindIsFiniteWithTheStartOnTheGround) {
  for (const auto& [name, kind] : kTerrainKindNames) {
    if (kind == TerrainKind::kScan) continue;  // TerrainScan.RellisFrame
    const Scenario s = flat_of_kind(kind);
    const World w = build_world(s, 3);
    EXPECT_TRUE(all_finite(w.ground)) << name;
    const double want =
        kind == TerrainKind::kRough ? RoughNoise(s.terrain, rough_seed(3))(0, 0) : 0.0;
    EXPECT_NEAR(w.ground.height_m(0.0, 0.0), want, 1e-5) << name;
    EXPECT_EQ(w.ground.x0_m, -10.0) << name;
    EXPECT_GE(w.ground.x_max_m(), terrain_end_x_m(s.terrain)) << name;
  }
}

TEST(TerrainKinds, ExampleScenariosLoad) {
  for (const char* name : {"sideslope18", "ditch", "saddle", "rough", "rellis-scan"}) {
    const Scenario s = test::shipped(name);
    EXPECT_EQ(s.name, name);
    EXPECT_NE(s.terrain.kind, TerrainKind::kProfile) << name;
    EXPECT_LE(s.goal.x_m, terrain_end_x_m(s.terrain)) << name;
  }
}

// The real off-road frame: the ground a Warthog would drive, from RELLIS-3D.
TEST(TerrainScan, RellisFrameRasterisesToDrivableGround) {
  RAMP_REQUIRE_SHARED(kRellisBin);
  const Scenario s = test::shipped("rellis-scan");
  const auto points =
      read_scan_ground(s.terrain, ramp::test::shared_path(kRellisBin).string(),
                       ramp::test::shared_path("data/ground/rellis3d/000001.label"));
  // 78,555 returns, of which the ground classes are about half.
  EXPECT_GT(points.size(), 20000u);
  EXPECT_LT(points.size(), 78555u);
  const World w = build_world(s, 1, RAMP_SOURCE_DIR);
  const Heightfield& g = w.ground;
  EXPECT_TRUE(all_finite(g));
  EXPECT_EQ(g.x0_m, -10.0);
  EXPECT_GE(g.x_max_m(), terrain_end_x_m(s.terrain));
  EXPECT_NEAR(g.y_max_m() - g.y0_m, s.terrain.width_m, s.terrain.resolution_m);
  EXPECT_NEAR(g.height_m(0.0, 0.0), 0.0, 1e-5);  // the start on the ground
  EXPECT_LT(max_sample_slope_deg(g), 45.0);
  EXPECT_GT(g.max_z_m - g.min_z_m, 0.2);  // real relief, not a plane
  // Along the route the ground is drivable: no 0.5 m step between samples.
  for (double x = 0.0; x < s.goal.x_m; x += 0.25) {
    EXPECT_LT(std::abs(g.height_m(x + 0.25, 0.0) - g.height_m(x, 0.0)), 0.5 * 0.25) << x;
  }
}

std::string write_file(const std::string& name, const std::string& bytes) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path, std::ios::binary) << bytes;
  return path.string();
}

TEST(TerrainScan, BadFilesAreErrorsThatNameTheKey) {
  Scenario s = flat_of_kind(TerrainKind::kScan);
  s.terrain.scan_file = "/nonexistent/000001.bin";
  s.terrain.scan_label_file = "/nonexistent/000001.label";
  try {
    (void)build_world(s, 1);
    FAIL() << "a missing scan built a world";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("terrain.scan_file: cannot open"), std::string::npos)
        << e.what();
  }
  // Three points, two labels.
  s.terrain.scan_file = write_file("ramp_terrain_test.bin", std::string(48, '\0'));
  s.terrain.scan_label_file = write_file("ramp_terrain_test.label", std::string(8, '\0'));
  EXPECT_THROW((void)build_world(s, 1), std::runtime_error);
  // Labels that match, but no ground class among them.
  s.terrain.scan_label_file = write_file("ramp_terrain_test.label", std::string(12, '\0'));
  try {
    (void)build_world(s, 1);
    FAIL() << "a scan without ground built a world";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no ground point"), std::string::npos) << e.what();
  }
}

TEST(TerrainScan, GroundClassesParse) {
  std::vector<std::uint32_t> c;
  EXPECT_TRUE(parse_ground_classes("1 3 10 23 31 33", c));
  EXPECT_EQ(c, (std::vector<std::uint32_t>{1, 3, 10, 23, 31, 33}));
  EXPECT_TRUE(parse_ground_classes("40, 44,48", c));
  EXPECT_EQ(c.size(), 3u);
  for (const char* bad : {"", " ", "1 x", "-1", "65536", "99999999999999999999", "1.5"}) {
    EXPECT_FALSE(parse_ground_classes(bad, c)) << bad;
  }
}

TEST(TerrainKinds, CrossChecksNameTheKey) {
  EXPECT_NE(test::first_problem("terrain: {kind: mountain}").find("one of 'profile' 'side_slope'"),
            std::string::npos);
  EXPECT_NE(test::first_problem("terrain: {kind: scan}").find("terrain.scan_file"),
            std::string::npos);
  EXPECT_NE(test::first_problem("terrain: {kind: scan, scan_file: a.bin, scan_label_file: a.label, "
                                "scan_ground_classes: 'dirt'}")
                .find("terrain.scan_ground_classes"),
            std::string::npos);
  EXPECT_NE(test::first_problem("terrain: {kind: saddle, hill_height_m: 2, saddle_drop_m: 3}")
                .find("terrain.saddle_drop_m"),
            std::string::npos);
  EXPECT_NE(test::first_problem("terrain: {kind: rough, rough_wavelength_min_m: 9}")
                .find("terrain.rough_wavelength_min_m"),
            std::string::npos);
  EXPECT_NE(test::first_problem("terrain: {kind: rough, rough_wavelength_min_m: 0.2}")
                .find("at least 2 x terrain.resolution_m"),
            std::string::npos);
  EXPECT_NE(test::first_problem("terrain: {kind: ditch, ditch_x_m: 900}").find("terrain.ditch_x_m"),
            std::string::npos);
  EXPECT_NE(test::first_problem("terrain: {kind: ditch, heightmap_file: h.txt}")
                .find("terrain.heightmap_file"),
            std::string::npos);
  // A goal past a saddle's far foot is on its terrain.
  EXPECT_EQ(test::first_problem("terrain: {kind: saddle}\ngoal: {x_m: 75}"), "");
  EXPECT_NE(test::first_problem("goal: {x_m: 75}").find("goal.x_m"), std::string::npos);
}

// Fuzzed extents cannot ask for unbounded memory: the grid is capped.
TEST(TerrainKinds, GridSizeIsCapped) {
  EXPECT_NE(test::first_problem("terrain: {resolution_m: 0.05, width_m: 500, runup_m: 500}")
                .find("terrain.resolution_m"),
            std::string::npos);
  EXPECT_NE(test::first_problem("terrain: {slope_deg: 0.000001, hill_height_m: 50}\ngoal: {x_m: 1}")
                .find("at most 8388608 samples"),
            std::string::npos);
  Scenario s = test::flat_ground();
  s.terrain.resolution_m = 0.05;
  s.terrain.width_m = 500.0;
  s.terrain.runup_m = 500.0;
  EXPECT_THROW((void)build_world(s, 1), std::runtime_error);
}

}  // namespace
}  // namespace ramp::sim
