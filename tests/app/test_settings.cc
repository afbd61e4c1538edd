#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>

#include "app/config/schema_yaml.hpp"
#include "app/config/settings.hpp"
#include "config_problems.hpp"

namespace ramp::app {
namespace {

std::string config_path(const std::string& name) {
  return std::string(RAMP_SOURCE_DIR) + "/config/" + name + ".yaml";
}

using test::any_contains;
const auto problems_of = test::config_problems;

class ShippedConfig : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedConfig, LoadsAndValidates) {
  EXPECT_NO_THROW((void)load_settings_file(config_path(GetParam())));
}

// Every parameter is written down in every shipped file (with its unit in the
// key name), so a reader never has to guess a default; the keys the pipeline
// preset sets are left to it, so that changing planner.pipeline is enough.
// (A robot's file is refused otherwise; the sim config keeps the habit.)
TEST_P(ShippedConfig, ListsEveryKey) {
  const YAML::Node root = YAML::LoadFile(config_path(GetParam()));
  const auto& preset = preset_keys();
  for (const auto& key : settings_keys()) {
    if (std::find(preset.begin(), preset.end(), key) != preset.end()) continue;
    EXPECT_TRUE(schema::has_key(root, key)) << GetParam() << ".yaml does not set " << key;
  }
}

INSTANTIATE_TEST_SUITE_P(All, ShippedConfig, ::testing::Values("warthog", "husky", "sim"));

TEST(Settings, PlatformsDifferWhereThePaperSaysSo) {
  const auto warthog = load_settings_file(config_path("warthog"));
  const auto husky = load_settings_file(config_path("husky"));
  const auto sim = load_settings_file(config_path("sim"));
  EXPECT_DOUBLE_EQ(warthog.vehicle.max_wheel_speed_mps, 3.0);
  EXPECT_DOUBLE_EQ(sim.vehicle.max_wheel_speed_mps, 5.0);
  EXPECT_DOUBLE_EQ(husky.vehicle.max_wheel_speed_mps, 1.0);
  EXPECT_NEAR(husky.vehicle.length_m, 0.99, 1e-9);
  EXPECT_DOUBLE_EQ(warthog.planner.horizon_s, 10.0);
  EXPECT_DOUBLE_EQ(warthog.planner.rate_hz, 20.0);
}

TEST(Settings, EmptyFileIsAllDefaults) {
  const auto s = load_settings_text("", "empty.yaml");
  EXPECT_DOUBLE_EQ(s.map.resolution_m, core::MapParams{}.resolution_m);
}

TEST(Settings, OutOfRangeValueNamesKeyValueAndRange) {
  const auto p = problems_of("map:\n  resolution_m: -1\n");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].find("test.yaml: map.resolution_m: found '-1'"), std::string::npos) << p[0];
  EXPECT_NE(p[0].find("[0.05, 1] m"), std::string::npos) << p[0];
}

TEST(Settings, UnknownKeyIsAnError) {
  const auto p = problems_of("map:\n  resolutoin_m: 0.2\n");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].find("map.resolutoin_m: unknown key"), std::string::npos) << p[0];
  EXPECT_NE(p[0].find("resolution_m"), std::string::npos) << "lists the known keys: " << p[0];
  EXPECT_TRUE(any_contains(problems_of("mapp: {}\n"), "mapp: unknown key"));
}

TEST(Settings, WrongTypesAndChoices) {
  EXPECT_TRUE(any_contains(problems_of("planner:\n  samples: many\n"),
                           "planner.samples: found 'many', allowed: an integer in [16, 65536]"));
  EXPECT_TRUE(any_contains(problems_of("planner:\n  samples: 100.5\n"), "planner.samples"));
  EXPECT_TRUE(any_contains(problems_of("planner:\n  pipeline: p9\n"),
                           "planner.pipeline: found 'p9', allowed: one of 'p1' 'p2' 'p3' 'ramp'"));
  EXPECT_TRUE(any_contains(problems_of("dds:\n  enabled: maybe\n"), "dds.enabled"));
  EXPECT_TRUE(any_contains(problems_of("map: 3\n"), "map: found '3', allowed: a mapping"));
  EXPECT_TRUE(any_contains(problems_of("planner:\n  alpha: .nan\n"), "planner.alpha"));
  EXPECT_TRUE(
      any_contains(problems_of("lidar:\n  allowed_sources: 1.2.3.4\n"), "lidar.allowed_sources"));
}

TEST(Settings, ReportsEveryProblemAtOnce) {
  const auto p = problems_of("map:\n  size_m: 0\n  resolution_m: 9\nplanner:\n  beta: 2\n");
  EXPECT_EQ(p.size(), 3u);
}

TEST(Settings, CrossKeyRules) {
  EXPECT_TRUE(any_contains(
      problems_of(
          "map:\n  ground:\n    obstacle_min_height_m: 2.0\n    obstacle_max_height_m: 1.0\n"),
      "map.ground.obstacle_min_height_m"));
  EXPECT_TRUE(any_contains(problems_of("planner:\n  horizon_s: 10.01\n"), "planner.horizon_s"));
  EXPECT_TRUE(any_contains(problems_of("lidar:\n  min_range_m: 5\n  max_range_m: 2\n"),
                           "lidar.min_range_m"));
  // The footprint disc must cover the robot's width (1.38 m by default).
  EXPECT_TRUE(any_contains(problems_of("planner:\n  footprint_radius_m: 0.6\n"),
                           "planner.footprint_radius_m: found '0.6', allowed: at least half of "
                           "vehicle.width_m (0.69)"));
  EXPECT_TRUE(problems_of("planner:\n  footprint_radius_m: 0.76\n").empty());
  // ... and its length (1.52 m).
  EXPECT_TRUE(any_contains(problems_of("planner:\n  footprint_radius_m: 0.7\n"),
                           "planner.footprint_radius_m: found '0.7', allowed: at least half of "
                           "vehicle.length_m (0.76)"));
  // Corner circles can cover what the centre disc does not.
  const std::string corners =
      "planner:\n  footprint_radius_m: 0.5\n  footprint_corner_x_m: 0.5\n"
      "  footprint_corner_y_m: 0.4\n  footprint_corner_radius_m: 0.3\n";
  EXPECT_TRUE(problems_of(corners).empty());
  EXPECT_TRUE(any_contains(problems_of(corners + "vehicle:\n  width_m: 1.6\n"),
                           "allowed: at least half of vehicle.width_m (0.8), or corner circles "
                           "that reach it (covered: 0.7 across, 0.8 along"));
  // The braking bound into the shadow needs the map's shadow layer.
  EXPECT_TRUE(any_contains(problems_of("planner:\n  unknown_stop_m: 1.0\n"),
                           "planner.unknown_stop_m: found '1', allowed: 0 unless "
                           "map.shadow_range_m > 0"));
  EXPECT_TRUE(problems_of("map:\n  shadow_range_m: 25\nplanner:\n  unknown_stop_m: 1.0\n").empty());
}

TEST(Settings, SyntaxErrorIsAConfigError) {
  EXPECT_TRUE(any_contains(problems_of("map: [1, 2\n"), "YAML syntax error"));
}

TEST(Settings, PipelinePresetPicksTheMappingMethod) {
  EXPECT_EQ(load_settings_text("planner:\n  pipeline: p1\n").map.method,
            core::MapMethod::kRaytrace);
  EXPECT_EQ(load_settings_text("planner:\n  pipeline: p2\n").map.method,
            core::MapMethod::kRaytrace);
  EXPECT_EQ(load_settings_text("planner:\n  pipeline: p3\n").map.method,
            core::MapMethod::kInflation);
  EXPECT_EQ(load_settings_text("planner:\n  pipeline: ramp\n").map.method,
            core::MapMethod::kInflation);
}

TEST(Settings, ExplicitKeysOverrideThePreset) {
  const auto p3 = load_settings_text("planner:\n  pipeline: p3\n");
  EXPECT_EQ(p3.planner.unknown_space, core::UnknownSpace::kImpenetrable);
  EXPECT_FALSE(p3.planner.risk_constraints);
  const auto p3_risk = load_settings_text("planner:\n  pipeline: p3\n  risk_constraints: true\n");
  EXPECT_TRUE(p3_risk.planner.risk_constraints);
  EXPECT_EQ(p3_risk.map.method, core::MapMethod::kInflation);
}

TEST(Settings, DescribeListsEveryKeyWithItsUnit) {
  const std::string text = describe_settings(default_settings());
  for (const auto& key : settings_keys()) {
    EXPECT_NE(text.find(key + ": "), std::string::npos) << key;
  }
  EXPECT_NE(text.find("map.resolution_m: 0.2  # [m]"), std::string::npos);
}

}  // namespace
}  // namespace ramp::app
