// Scenario files go through the robot configs' schema machinery: every
// shipped file loads, a bad value is an error naming the key, the value and
// what is allowed, and the seed alone decides where the rocks are.
#include <gtest/gtest.h>

#include "app/config/schema_yaml.hpp"
#include "app/config/settings.hpp"
#include "app/sim/world.hpp"
#include "sim_fixture.hpp"

namespace ramp::sim {
namespace {

TEST(SimScenario, ShippedScenariosLoad) {
  for (const char* name : {"hill30", "husky-hill30", "warthog-cones25"}) {
    const Scenario s = test::shipped(name);
    EXPECT_EQ(s.name, name);
    EXPECT_NE(describe_scenario(s).find("terrain.slope_deg:"), std::string::npos);
  }
  EXPECT_EQ(test::shipped("husky-hill30").platform, Platform::kHusky);
  EXPECT_EQ(test::shipped("warthog-cones25").lidar.model, SimLidarModel::kVlp32c);
}

TEST(SimScenario, BadValuesNameKeyValueAndAllowed) {
  EXPECT_EQ(test::first_problem("terrain: {slope_deg: 70}"),
            "t.yaml: terrain.slope_deg: found '70', allowed: a number in [0, 45] deg (line 1, "
            "column 22)");
  EXPECT_NE(test::first_problem("platform: tank").find("one of 'warthog' 'husky'"),
            std::string::npos);
  EXPECT_NE(test::first_problem("rocks: {colour: red}").find("rocks.colour"), std::string::npos);
  EXPECT_NE(
      test::first_problem("rocks: {size_min_m: 2.0, size_max_m: 1.0}").find("rocks.size_min_m"),
      std::string::npos);
  EXPECT_THROW((void)load_scenario_file("/nonexistent.yaml"), app::ConfigError);
  // Scenarios share the robot configs' one-document reader.
  EXPECT_NE(test::first_problem("terrain: {slope_deg: 20}\n---\nrocks: {count: 3}\n")
                .find("t.yaml: the file holds more than one YAML document"),
            std::string::npos);
}

TEST(SimScenario, KeysComeFromTheSchema) {
  const auto keys = app::schema::keys_of<Scenario>();
  EXPECT_NE(std::find(keys.begin(), keys.end(), "rocks.count"), keys.end());
  EXPECT_NE(std::find(keys.begin(), keys.end(), "outcome.tip_roll_deg"), keys.end());
}

TEST(SimScenario, RocksFromTheSeedOnThePlateau) {
  const Scenario s = test::shipped("hill30");
  const World a = build_world(s, 7), b = build_world(s, 7), c = build_world(s, 8);
  ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
  for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
    EXPECT_EQ(a.obstacles[i].center_m, b.obstacles[i].center_m);
  }
  EXPECT_NE(a.obstacles.front().center_m, c.obstacles.front().center_m);
  int rocks = 0;
  for (const auto& o : a.obstacles) {
    if (o.structure) {
      EXPECT_GT(o.center_m.x(), plateau_end_x_m(s.terrain));
      continue;
    }
    ++rocks;
    EXPECT_GE(o.center_m.x(), crest_x_m(s.terrain) + s.rocks.from_crest_m);
    EXPECT_LE(o.center_m.x(), crest_x_m(s.terrain) + s.rocks.to_crest_m);
    EXPECT_NEAR(o.center_m.z() - 0.5 * o.half_m.x(), s.terrain.hill_height_m, 1e-3);
  }
  EXPECT_EQ(rocks, s.rocks.count);
}

TEST(SimScenario, TerrainFollowsTheProfile) {
  const Scenario s = test::shipped("hill30");
  const World w = build_world(s, 1);
  EXPECT_NEAR(w.ground.height_m(0.0, 0.0), 0.0, 1e-6);
  EXPECT_NEAR(w.ground.height_m(crest_x_m(s.terrain) + 5.0, 3.0), 6.0, 1e-5);
  const double mid = s.terrain.runup_m + slope_length_m(s.terrain) / 2;
  EXPECT_NEAR((w.ground.height_m(mid + 0.5, 0) - w.ground.height_m(mid - 0.5, 0)),
              std::tan(30.0 * std::numbers::pi / 180.0), 1e-3);
}

}  // namespace
}  // namespace ramp::sim
