// Scenario families: the seed alone decides a sample, every value stays in
// its range or among its choices, a sample written out reloads to the same
// scenario, a bad family is an error naming the key, the shipped family
// samples valid scenarios, and the feasibility judgement and the factor
// tables say what they should.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "app/config/settings.hpp"
#include "app/sim/experiment.hpp"
#include "app/sim/factors.hpp"
#include "app/sim/family.hpp"
#include "app/sim/feasibility.hpp"
#include "app/sim/summary.hpp"
#include "app/sim/world.hpp"
#include "sim_fixture.hpp"

namespace ramp::sim {
namespace {

namespace fs = std::filesystem;

std::string offroad_path() {
  return std::string(RAMP_SOURCE_DIR) + "/config/scenarios/families/offroad.yaml";
}

// Every problem of a family text, one a line ("" when it loads).
std::string problems_of(const std::string& yaml) {
  try {
    (void)load_family_text(yaml, "f.yaml");
  } catch (const app::ConfigError& e) {
    std::string all;
    for (const auto& p : e.problems()) all += p + "\n";
    return all;
  }
  return "";
}

std::string factor(const SampledScenario& s, const std::string& name) {
  for (const auto& [n, v] : s.factors) {
    if (n == name) return v;
  }
  ADD_FAILURE() << "no factor " << name;
  return "";
}

TEST(SimFamily, SameSeedSameScenarioOtherSeedsDiffer) {
  const Family f = load_family_file(offroad_path());
  const SampledScenario a = sample_family(f, 7), b = sample_family(f, 7);
  EXPECT_EQ(a.yaml, b.yaml);
  EXPECT_EQ(describe_scenario(a.scenario), describe_scenario(b.scenario));
  EXPECT_EQ(a.scenario.name, "offroad#7");
  std::set<std::string> texts;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) texts.insert(sample_family(f, seed).yaml);
  EXPECT_EQ(texts.size(), 20u);
}

TEST(SimFamily, ShippedFamilySamples200ValidScenariosInTheirRanges) {
  const Family f = load_family_file(offroad_path());
  EXPECT_EQ(f.name, "offroad");
  EXPECT_DOUBLE_EQ(f.feasibility_margin, 0.8);
  std::set<std::string> platforms, shapes, models;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    SampledScenario s;
    ASSERT_NO_THROW(s = sample_family(f, seed)) << "seed " << seed;
    ASSERT_EQ(s.factors.size(), f.dimensions.size());
    for (std::size_t i = 0; i < f.dimensions.size(); ++i) {
      const FamilyDimension& d = f.dimensions[i];
      const std::string& v = s.factors[i].second;
      EXPECT_EQ(s.factors[i].first, d.name);
      // A dimension sampled only in some variants (a terrain kind's own keys)
      // is empty in the trials of the others.
      if (v.empty()) continue;
      if (d.numeric) {
        const double x = std::stod(v);
        // A terrain kind without the hill writes hill_height_m 0 over the range.
        if (d.name == "terrain.hill_height_m" && x == 0.0) continue;
        EXPECT_GE(x, d.min) << d.name << " seed " << seed;
        EXPECT_LE(x, d.max) << d.name << " seed " << seed;
      } else {
        EXPECT_NE(std::find(d.choices.begin(), d.choices.end(), v), d.choices.end())
            << d.name << " = " << v << " seed " << seed;
      }
    }
    const Scenario& sc = s.scenario;
    EXPECT_GE(sc.terrain.slope_deg, 10.0);
    EXPECT_LE(sc.terrain.slope_deg, 35.0);
    EXPECT_GE(sc.terrain.friction, 0.6);
    EXPECT_LE(sc.terrain.friction, 1.0);
    EXPECT_LE(std::abs(sc.start.yaw_deg), 30.0);
    EXPECT_LE(sc.rocks.size_min_m, sc.rocks.size_max_m);
    // The platform variant switches vehicle, robot config and drive as one.
    const std::string platform = factor(s, "variants.platform");
    platforms.insert(platform);
    if (platform == "husky") {
      EXPECT_EQ(sc.platform, Platform::kHusky);
      EXPECT_EQ(sc.robot_config, "config/husky.yaml");
      EXPECT_EQ(sc.drive.reflected_inertia_kgm2, 1.0);  // as husky-hill30.yaml
      EXPECT_LE(sc.rocks.count, 8);
    } else {
      EXPECT_EQ(sc.platform, Platform::kWarthog);
      EXPECT_EQ(sc.robot_config, "config/sim.yaml");
      EXPECT_EQ(sc.drive.reflected_inertia_kgm2, 5.0);
      EXPECT_GE(sc.rocks.count, 4);
    }
    // On a hill, the goal is on the plateau, short of the structures beyond it.
    const std::string kind = factor(s, "variants.terrain");
    if (kind == "hill" || kind == "rough") {
      EXPECT_GT(sc.goal.x_m, crest_x_m(sc.terrain));
      EXPECT_LT(sc.goal.x_m + sc.goal.radius_m, plateau_end_x_m(sc.terrain));
    } else {
      EXPECT_EQ(sc.structures.count,
                kind == "saddle" || kind == "side_slope" || kind == "ditch" || kind == "scan"
                    ? 0
                    : sc.structures.count);
    }
    shapes.insert(factor(s, "rocks.shape"));
    models.insert(factor(s, "lidar.model"));
  }
  EXPECT_EQ(platforms, (std::set<std::string>{"warthog", "husky"}));
  EXPECT_EQ(shapes, (std::set<std::string>{"sphere", "cylinder", "box"}));
  EXPECT_EQ(models, (std::set<std::string>{"vlp16", "vlp32c"}));
}

TEST(SimFamily, DimensionsAreColumnsInTheFilesOrder) {
  const Family f = load_family_file(offroad_path());
  std::vector<std::string> names;
  for (const auto& d : f.dimensions) names.push_back(d.name);
  ASSERT_GE(names.size(), 2u);
  EXPECT_EQ(names[0], "variants.platform");
  EXPECT_EQ(names[1], "variants.terrain");
  const auto dim = [&](const std::string& n) {
    const auto it = std::find_if(f.dimensions.begin(), f.dimensions.end(),
                                 [&](const FamilyDimension& d) { return d.name == n; });
    EXPECT_NE(it, f.dimensions.end()) << n;
    return it == f.dimensions.end() ? FamilyDimension{} : *it;
  };
  EXPECT_EQ(dim("variants.platform").choices, (std::vector<std::string>{"warthog", "husky"}));
  const FamilyDimension slope = dim("terrain.slope_deg");
  EXPECT_TRUE(slope.numeric);
  EXPECT_DOUBLE_EQ(slope.min, 10.0);
  EXPECT_DOUBLE_EQ(slope.max, 35.0);
  // A range in both variants: the union of the two.
  const FamilyDimension height = dim("terrain.hill_height_m");
  EXPECT_DOUBLE_EQ(height.min, 1.5);
  EXPECT_DOUBLE_EQ(height.max, 5.0);
  for (const char* n : {"odometry.position_noise_m", "odometry.yaw_noise_deg", "odometry.latency_s",
                        "lidar.z_m", "rocks.min_gap_m", "start.y_m", "goal.y_m"}) {
    EXPECT_TRUE(dim(n).numeric) << n;
  }
}

TEST(SimFamily, WrittenScenarioReloadsToTheSameScenario) {
  const Family f = load_family_file(offroad_path());
  const fs::path dir = fs::temp_directory_path() / "ramp_sim_test_family";
  fs::create_directories(dir);
  for (std::uint64_t seed : {1u, 2u, 3u, 99u}) {
    const SampledScenario s = sample_family(f, seed);
    const std::string path = (dir / ("seed_" + std::to_string(seed) + ".yaml")).string();
    std::ofstream(path) << s.yaml;
    const Scenario back = load_scenario_file(path);
    EXPECT_EQ(describe_scenario(back), describe_scenario(s.scenario)) << s.yaml;
    EXPECT_EQ(back.name, "offroad#" + std::to_string(seed));
  }
}

TEST(SimFamily, IntegerKeysTakeWholeNumbersAndEveryValueInReach) {
  const Family f = load_family_text("name: t\nrocks: {count: {min: 2, max: 5}}\n", "t.yaml");
  std::set<int> counts;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const SampledScenario s = sample_family(f, seed);
    const std::string v = factor(s, "rocks.count");
    EXPECT_EQ(std::to_string(s.scenario.rocks.count), v);
    counts.insert(s.scenario.rocks.count);
  }
  EXPECT_EQ(counts, (std::set<int>{2, 3, 4, 5}));
}

TEST(SimFamily, AddingAKeyLeavesTheOthersValues) {
  const std::string base = "name: t\nterrain: {slope_deg: {min: 10, max: 30}}\n";
  const Family a = load_family_text(base, "a.yaml");
  const Family b = load_family_text(
      base + "odometry: {latency_s: {min: 0.01, max: 0.05}}\nlidar: {model: [vlp16, vlp32c]}\n",
      "b.yaml");
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    EXPECT_EQ(sample_family(a, seed).scenario.terrain.slope_deg,
              sample_family(b, seed).scenario.terrain.slope_deg);
  }
}

TEST(SimFamily, AChoiceOfMappingsSwitchesKeysTogether) {
  const Family f = load_family_text(
      "name: t\n"
      "platform:\n"
      "  - {platform: warthog, robot_config: config/sim.yaml, drive: {reflected_inertia_kgm2: 5}}\n"
      "  - {platform: husky, robot_config: config/husky.yaml}\n"
      "rocks:\n"
      "  - {label: few, count: 2}\n"
      "  - {label: many, count: {min: 20, max: 30}, shape: box}\n",
      "t.yaml");
  std::set<std::string> seen;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const SampledScenario s = sample_family(f, seed);
    const bool husky = s.scenario.platform == Platform::kHusky;
    EXPECT_EQ(factor(s, "platform"), husky ? "husky" : "warthog");
    EXPECT_EQ(s.scenario.robot_config, husky ? "config/husky.yaml" : "config/sim.yaml");
    EXPECT_EQ(s.scenario.drive.reflected_inertia_kgm2, husky ? 0.0 : 5.0);
    const std::string rocks = factor(s, "rocks");
    seen.insert(factor(s, "platform") + "/" + rocks);
    if (rocks == "few") {
      EXPECT_EQ(s.scenario.rocks.count, 2);
      EXPECT_EQ(factor(s, "rocks.count"), "2");  // not sampled in this option: its value
    } else {
      EXPECT_EQ(rocks, "many");
      EXPECT_GE(s.scenario.rocks.count, 20);
      EXPECT_EQ(s.scenario.rocks.shape, ObstacleShape::kBox);
    }
  }
  EXPECT_EQ(seen.size(), 4u);
}

TEST(SimFamily, BadFamiliesNameTheKeyTheValueAndWhatIsAllowed) {
  EXPECT_EQ(problems_of("name: t\nterrain: {slope_deg: {min: 30, max: 10}}\n"),
            "f.yaml: terrain.slope_deg: found '{min: 30, max: 10}', allowed: a range with min "
            "<= max (line 2, column 22)\n");
  EXPECT_NE(problems_of("terrain: {slope_deg: {min: 10, max: 50}}")
                .find("terrain.slope_deg.max: found '50', allowed: a number in [0, 45] deg"),
            std::string::npos);
  EXPECT_NE(problems_of("rocks: {colour: [red, blue]}").find("f.yaml: rocks.colour: unknown key"),
            std::string::npos);
  EXPECT_NE(problems_of("rocks: {shape: [sphere, pyramid]}")
                .find("rocks.shape: found 'pyramid', allowed: one of 'sphere' 'cylinder' 'box'"),
            std::string::npos);
  EXPECT_NE(problems_of("rocks: {count: {min: 1.5, max: 3}}")
                .find("rocks.count.min: found '1.5', allowed: an integer in [0, 200]"),
            std::string::npos);
  EXPECT_NE(problems_of("platform: {min: 1, max: 2}").find("platform: found '{min: 1, max: 2}'"),
            std::string::npos);
  EXPECT_NE(problems_of("terrain: {slope_deg: {min: 10}}").find("a range {min: A, max: B}"),
            std::string::npos);
  EXPECT_NE(problems_of("rocks: {shape: []}").find("a non-empty list of choices"),
            std::string::npos);
  EXPECT_NE(problems_of("variants: {platform: [{platfrom: husky}]}")
                .find("f.yaml: platfrom: unknown key"),
            std::string::npos);
  EXPECT_NE(problems_of("variants: [a, b]").find("variants: found '<a list>'"), std::string::npos);
  EXPECT_NE(problems_of("feasibility_margin: 2").find("feasibility_margin: found '2'"),
            std::string::npos);
  EXPECT_NE(problems_of("label: x").find("label: unknown key"), std::string::npos);
  EXPECT_NE(problems_of("terrain: {slope_deg: 10, slope_deg: 20}").find("more than once"),
            std::string::npos);
  // Both ends valid alone, the scenario's cross-check fails at one: that end is named.
  const std::string at_end = problems_of("goal: {x_m: {min: 10, max: 500}}");
  EXPECT_NE(at_end.find("with goal.x_m at its max (500): goal.x_m: found '500', allowed: on the "
                        "terrain"),
            std::string::npos)
      << at_end;
  // The same in one variant only.
  const std::string in_variant = problems_of(
      "goal: {x_m: 40}\nvariants: {size: [{label: big}, {label: small, terrain: {plateau_m: 1, "
      "beyond_m: 0}}]}");
  EXPECT_NE(in_variant.find("with variants.size = small: goal.x_m: found '40'"), std::string::npos)
      << in_variant;
  EXPECT_THROW((void)load_family_file("/nonexistent.yaml"), app::ConfigError);
}

Scenario hill(double slope_deg, double friction) {
  Scenario s = test::shipped("hill30");
  s.terrain.slope_deg = slope_deg;
  s.terrain.friction = friction;
  return s;
}

TEST(SimFamily, FeasibilityIsTheFrictionBoundOnTheSteepestSlope) {
  const Scenario steep = hill(35.0, 0.6), gentle = hill(20.0, 1.0);
  const World ws = build_world(steep, 1), wg = build_world(gentle, 1);
  EXPECT_NEAR(steepest_route_slope_deg(steep, ws), 35.0, 0.2);
  EXPECT_NEAR(steepest_route_slope_deg(gentle, wg), 20.0, 0.2);
  const Feasibility no = judge_feasibility(steep, ws, 0.8);
  EXPECT_FALSE(no.feasible) << no.reason;
  EXPECT_NE(no.reason.find("35.0 deg"), std::string::npos) << no.reason;
  EXPECT_EQ(no.reason.find(','), std::string::npos);  // a trials.csv cell
  EXPECT_TRUE(judge_feasibility(gentle, wg, 0.8).feasible);
  // The shipped scenarios are all feasible.
  for (const char* name : {"hill30", "husky-hill30", "warthog-cones25", "gentle10"}) {
    const Scenario s = test::shipped(name);
    EXPECT_TRUE(judge_feasibility(s, build_world(s, 1)).feasible) << name;
  }
}

TEST(SimFamily, NumericFactorsInFourBinsChoicesOneEach) {
  FamilyDimension slope{"terrain.slope_deg", true, 10.0, 35.0, {}};
  const auto bins = factor_bins(slope);
  ASSERT_EQ(bins.size(), 4u);
  EXPECT_EQ(bins[0].label, "[10, 16.2)");
  EXPECT_EQ(bins[3].label, "[28.8, 35]");
  EXPECT_EQ(factor_bin(slope, bins, "10"), 0);
  EXPECT_EQ(factor_bin(slope, bins, "22.4"), 1);
  EXPECT_EQ(factor_bin(slope, bins, "35"), 3);
  EXPECT_EQ(factor_bin(slope, bins, "36"), -1);
  EXPECT_EQ(factor_bin(slope, bins, ""), -1);
  FamilyDimension shape{"rocks.shape", false, 0, 0, {"sphere", "box"}};
  EXPECT_EQ(factor_bin(shape, factor_bins(shape), "box"), 1);
}

TEST(SimFamily, FactorTablesAndSummaryLeaveInfeasibleTrialsApart) {
  const fs::path dir = fs::temp_directory_path() / "ramp_sim_test_factors";
  fs::remove_all(dir);
  fs::create_directories(dir);
  // Four trials a pipeline: two at gentle slopes (one reached the goal),
  // two steep ones of which one is infeasible.
  std::ofstream csv(dir / "trials.csv");
  csv << kTrialsHeader << "," << kTrialsFeasibilityHeader << ",f_terrain.slope_deg,f_lidar.model\n";
  const auto row = [&](const char* p, int seed, const char* outcome, const char* feasible,
                       const char* slope, const char* model) {
    csv << "t#" << seed << "," << p << "," << seed << "," << outcome << ","
        << (std::string(outcome) == "goal" ? "20" : "") << ",2.5,4,2,1,1.5,,,"
        << "3,20,1,2,1,2,20,5," << feasible << ",why,10,0,," << slope << "," << model << "\n";
  };
  for (const char* p : {"p1", "ramp60"}) {
    row(p, 1, "goal", "1", "11", "vlp16");
    row(p, 2, "collision", "1", "12", "vlp16");
    row(p, 3, "goal", "1", "34", "vlp32c");
    row(p, 4, "slide", "0", "35", "vlp32c");
  }
  csv.close();
  write_factor_spec(
      (dir / kFactorSpecFile).string(),
      {{"terrain.slope_deg", true, 10, 35, {}}, {"lidar.model", false, 0, 0, {"vlp16", "vlp32c"}}});
  const std::string md = write_factors(dir.string(), "t", {"p1", "ramp60"});
  EXPECT_NE(md.find("## terrain.slope_deg"), std::string::npos);
  EXPECT_NE(md.find("| [10, 16.2) | p1 | 2 | 50% [9, 91] | 50% [9, 91] | 0 |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| [28.8, 35] | ramp60 | 1 | 100% [21, 100] | 0% [0, 79] | 1 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| vlp32c | p1 | 1 |"), std::string::npos) << md;
  EXPECT_TRUE(fs::exists(dir / "factors.csv"));
  const std::string summary = write_summary(dir.string(), "t", {"p1", "ramp60"});
  EXPECT_NE(summary.find("| p1 | 3 | 67% [21, 94] |"), std::string::npos) << summary;
  EXPECT_NE(summary.find("Infeasible trials"), std::string::npos);
  EXPECT_NE(summary.find("| ramp60 | 1 | 0 | 0 | 1 | 0 |"), std::string::npos) << summary;
}

TEST(SimFamily, CommandLineTakesAFamilyOrAScenario) {
  const Options o =
      parse_options({"run", "--family", "f.yaml", "--seed", "3", "--write-scenario", "s.yaml"});
  EXPECT_EQ(o.family, "f.yaml");
  EXPECT_EQ(o.write_scenario, "s.yaml");
  EXPECT_EQ(parse_options({"sample-family", "f.yaml", "--seed", "4"}).family, "f.yaml");
  EXPECT_THROW(parse_options({"run", "--family", "f", "--scenario", "s"}), app::ConfigError);
  EXPECT_THROW(parse_options({"run"}), app::ConfigError);
  EXPECT_THROW(parse_options({"run", "--scenario", "s", "--write-scenario", "x"}),
               app::ConfigError);
  EXPECT_THROW(parse_options({"sample-family"}), app::ConfigError);
  EXPECT_THROW(parse_options({"hil", "--family", "f"}), app::ConfigError);
}

}  // namespace
}  // namespace ramp::sim
