// The experiment command: confidence intervals, a reduced run of two
// pipelines, and --shard i/n parts merged into the same trials as one run,
// for a scenario and for a family.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/sim/experiment.hpp"
#include "app/sim/stats.hpp"
#include "sim_fixture.hpp"

namespace ramp::sim {
namespace {

namespace fs = std::filesystem;

TEST(SimExperiment, WilsonIntervals) {
  const auto [lo0, hi0] = wilson_95(0, 50);
  EXPECT_DOUBLE_EQ(lo0, 0.0);
  EXPECT_NEAR(hi0, 0.0713, 5e-4);
  const auto [lo, hi] = wilson_95(48, 50);
  EXPECT_NEAR(lo, 0.8654, 5e-4);
  EXPECT_NEAR(hi, 0.9890, 5e-4);
}

TEST(SimExperiment, BootstrapIsSeededAndBracketsTheMean) {
  const std::vector<double> x{2.0, 2.5, 3.0, 3.5, 4.0, 2.2, 3.1};
  const auto a = bootstrap_mean_95(x, 7), b = bootstrap_mean_95(x, 7);
  EXPECT_EQ(a, b);
  EXPECT_LT(a.first, 2.9);
  EXPECT_GT(a.second, 2.9);
}

// Rows without the wall-clock columns (plan/map ms, wall_s), sorted.
std::vector<std::string> deterministic_rows(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> rows;
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::string cell, kept;
    for (int i = 0; std::getline(s, cell, ','); ++i) {
      if (i < 14 || i == 18) kept += cell + ",";
    }
    rows.push_back(kept);
  }
  std::sort(rows.begin(), rows.end());
  return rows;
}

// Runs the experiment of `args` whole (dir/all) and as two shards (dir/s0,
// dir/s1), and merges the shards into dir/merged.
void run_whole_and_in_shards(const fs::path& dir, const std::vector<std::string>& args) {
  const auto run = [&](const std::vector<std::string>& extra) {
    std::vector<std::string> a = args;
    a.insert(a.end(), extra.begin(), extra.end());
    return run_experiment(parse_options(a));
  };
  ASSERT_EQ(run({"--out", (dir / "all").string()}), 0);
  ASSERT_EQ(run({"--out", (dir / "s0").string(), "--shard", "0/2"}), 0);
  ASSERT_EQ(run({"--out", (dir / "s1").string(), "--shard", "1/2"}), 0);
  ASSERT_EQ(merge_parts(parse_options({"merge", "--out", (dir / "merged").string(), "--no-figures",
                                       (dir / "s0").string(), (dir / "s1").string()})),
            0);
}

TEST(SimExperiment, ShardsMergeIntoTheSameTrials) {
  const fs::path dir = fs::temp_directory_path() / "ramp_sim_test_experiment";
  fs::remove_all(dir);
  fs::create_directories(dir);
  // hill30, cut short: the test checks the bookkeeping, not the outcome.
  std::ifstream base(test::scenario_path("hill30"));
  std::stringstream text;
  text << base.rdbuf();
  std::string yaml = text.str();
  yaml.replace(yaml.find("time_limit_s: 60.0"), 18, "time_limit_s: 2.0");
  const std::string scenario = (dir / "short.yaml").string();
  std::ofstream(scenario) << yaml;

  const std::vector<std::string> args{"experiment",
                                      "--scenario",
                                      scenario,
                                      "--config",
                                      std::string(RAMP_SOURCE_DIR) + "/config/sim.yaml",
                                      "--pipelines",
                                      "p1,ramp60",
                                      "--trials",
                                      "1",
                                      "--seed",
                                      "5",
                                      "--jobs",
                                      "2",
                                      "--no-figures"};
  ASSERT_NO_FATAL_FAILURE(run_whole_and_in_shards(dir, args));
  const auto all = deterministic_rows((dir / "all/trials.csv").string());
  EXPECT_EQ(all.size(), 2u);
  EXPECT_EQ(all, deterministic_rows((dir / "merged/trials.csv").string()));
  EXPECT_EQ(deterministic_rows((dir / "s0/trials.csv").string()).size(), 1u);
  std::ifstream summary(dir / "merged/summary.md");
  std::stringstream md;
  md << summary.rdbuf();
  EXPECT_NE(md.str().find("| p1 | 1 |"), std::string::npos) << md.str();
  EXPECT_NE(md.str().find("| ramp60 | 1 |"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "merged/traces/ramp60_5.csv"));
}

std::string text_of(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A family experiment: trial i samples its scenario from seed S + i, every
// pipeline runs it, the factors and the feasibility are columns that a merge
// of shards keeps, and each trial's scenario is written to rerun it.
TEST(SimExperiment, FamilyTrialsCarryTheirFactorsThroughShards) {
  const fs::path dir = fs::temp_directory_path() / "ramp_sim_test_family_experiment";
  fs::remove_all(dir);
  fs::create_directories(dir);
  // Cut short (the bookkeeping is checked, not the outcome); slippery ground
  // makes some trials infeasible on the 30 deg hill.
  const std::string family = (dir / "short.yaml").string();
  std::ofstream(family) << "name: short\n"
                           "terrain: {friction: [0.3, 1.0]}\n"
                           "rocks: {count: {min: 2, max: 6}}\n"
                           "outcome: {time_limit_s: 1.0}\n";
  const std::vector<std::string> args{"experiment", "--family", family, "--pipelines",
                                      "p1,ramp60",  "--trials", "2",    "--seed",
                                      "5",          "--jobs",   "2",    "--no-figures"};
  ASSERT_NO_FATAL_FAILURE(run_whole_and_in_shards(dir, args));
  const std::string csv = text_of(dir / "all/trials.csv");
  EXPECT_NE(
      csv.find(
          ",feasible,feasibility,end_x_m,end_y_m,stand_reason,f_terrain.friction,f_rocks.count\n"),
      std::string::npos)
      << csv;
  EXPECT_NE(csv.find("short#5,p1,5,"), std::string::npos);
  EXPECT_NE(csv.find("short#6,ramp60,6,"), std::string::npos);
  EXPECT_EQ(deterministic_rows((dir / "all/trials.csv").string()),
            deterministic_rows((dir / "merged/trials.csv").string()));
  EXPECT_EQ(text_of(dir / "all/trials.csv").substr(0, csv.find('\n')),
            text_of(dir / "merged/trials.csv").substr(0, csv.find('\n')));
  // The same scenario for both pipelines of a trial: the scenario file is
  // written once a seed and reloads.
  const Scenario s5 = load_scenario_file((dir / "all/scenarios/seed_5.yaml").string());
  EXPECT_EQ(s5.name, "short#5");
  EXPECT_TRUE(fs::exists(dir / "merged/scenarios/seed_6.yaml"));
  EXPECT_TRUE(fs::exists(dir / "merged/factors_spec.csv"));
  const std::string factors = text_of(dir / "merged/factors.md");
  EXPECT_NE(factors.find("## terrain.friction"), std::string::npos) << factors;
  EXPECT_NE(factors.find("## rocks.count"), std::string::npos);
  EXPECT_NE(text_of(dir / "merged/summary.md").find("factors.md"), std::string::npos);
}

}  // namespace
}  // namespace ramp::sim
