// The experiment command: confidence intervals, a reduced run of two
// pipelines, --shard i/n parts merged into the same trials as one run (for a
// scenario and for a family), the manifest, merge's refusals, a killed run
// resumed, and the shard of an array job.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "app/sim/child_process.hpp"
#include "app/sim/experiment.hpp"
#include "app/sim/manifest.hpp"
#include "app/sim/stats.hpp"
#include "sanitized.hpp"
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

// Rows without the wall-clock columns (plan/map ms, wall_s), in file order.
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
  return rows;
}

std::string text_of(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The message an in-process command is refused with ("" when it runs).
template <class F>
std::string refusal(F command) {
  try {
    command();
  } catch (const app::ConfigError& e) {
    return e.what();
  }
  return "";
}

int merge(const fs::path& out, const std::vector<fs::path>& parts) {
  std::vector<std::string> args{"merge", "--out", out.string(), "--no-figures"};
  for (const auto& p : parts) args.push_back(p.string());
  return merge_parts(parse_options(args));
}

// Runs the experiment of `args` whole (dir/all) and as two shards (dir/s0,
// dir/s1), and merges the shards into dir/merged. False when one failed.
bool run_whole_and_in_shards(const fs::path& dir, const std::vector<std::string>& args) {
  const auto run = [&](const std::vector<std::string>& extra) {
    std::vector<std::string> a = args;
    a.insert(a.end(), extra.begin(), extra.end());
    return run_experiment(parse_options(a));
  };
  return run({"--out", (dir / "all").string()}) == 0 &&
         run({"--out", (dir / "s0").string(), "--shard", "0/2"}) == 0 &&
         run({"--out", (dir / "s1").string(), "--shard", "1/2"}) == 0 &&
         merge(dir / "merged", {dir / "s0", dir / "s1"}) == 0;
}

// One experiment of hill30 cut short (the bookkeeping is checked, not the
// outcome): p1 and ramp60 on seed 5, run whole (dir/all) and as two shards
// (dir/s0, dir/s1) merged into dir/merged, once for the tests below.
class SimExperimentRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / "ramp_sim_test_experiment";
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::string yaml = text_of(test::scenario_path("hill30"));
    yaml.replace(yaml.find("time_limit_s: 60.0"), 18, "time_limit_s: 2.0");
    std::ofstream(dir_ / "short.yaml") << yaml;
    ok_ = run_whole_and_in_shards(dir_, args({}));
  }
  void SetUp() override { ASSERT_TRUE(ok_) << "the experiment runs failed"; }

  static std::vector<std::string> args(const std::vector<std::string>& extra) {
    std::vector<std::string> a{"experiment",
                               "--scenario",
                               (dir_ / "short.yaml").string(),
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
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }
  static int run(const std::vector<std::string>& extra) {
    return run_experiment(parse_options(args(extra)));
  }

  static inline fs::path dir_;
  static inline bool ok_ = false;
};

TEST_F(SimExperimentRun, ShardsMergeIntoTheSameTrials) {
  const auto all = deterministic_rows((dir_ / "all/trials.csv").string());
  EXPECT_EQ(all.size(), 2u);
  // In the experiment's order, as one run writes them.
  EXPECT_EQ(all, deterministic_rows((dir_ / "merged/trials.csv").string()));
  EXPECT_EQ(deterministic_rows((dir_ / "s0/trials.csv").string()).size(), 1u);
  const std::string md = text_of(dir_ / "merged/summary.md");
  EXPECT_NE(md.find("| p1 | 1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| ramp60 | 1 |"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir_ / "merged/traces/ramp60_5.csv"));
}

TEST_F(SimExperimentRun, ManifestSaysWhatRan) {
  const auto m = nlohmann::json::parse(text_of(dir_ / "s1/manifest.json"));
  const auto& e = m.at("experiment");
  EXPECT_EQ(e.at("commit").get<std::string>(), source_commit());
  EXPECT_EQ(e.at("source").at("kind"), "scenario");
  EXPECT_EQ(e.at("source").at("sha256"), file_sha256((dir_ / "short.yaml").string()));
  ASSERT_EQ(m.at("robot_configs").size(), 1u);
  EXPECT_EQ(m.at("robot_configs")[0].at("name"), "config/sim.yaml");
  EXPECT_EQ(m.at("robot_configs")[0].at("sha256"),
            file_sha256(std::string(RAMP_SOURCE_DIR) + "/config/sim.yaml"));
  EXPECT_EQ(e.at("pipelines"), nlohmann::json({"p1", "ramp60"}));
  EXPECT_EQ(e.at("first_seed"), 5);
  EXPECT_EQ(e.at("trials"), 1);
  EXPECT_EQ(m.at("shard"), nlohmann::json({{"index", 1}, {"count", 2}, {"from", "--shard"}}));
  // `sha256sum` of an empty file: the digest is the standard one.
  std::ofstream(dir_ / "empty");
  EXPECT_EQ(file_sha256((dir_ / "empty").string()),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST_F(SimExperimentRun, MergeRefusesDuplicatesGapsAndOtherExperiments) {
  const fs::path out = dir_ / "refused";
  const std::string twice = refusal([&] { merge(out, {dir_ / "s0", dir_ / "s1", dir_ / "s0"}); });
  EXPECT_NE(twice.find("merge: trial p1 seed 5 is in '" + (dir_ / "s0").string() + "' and in '" +
                       (dir_ / "s0").string() + "/trials.csv' line 2"),
            std::string::npos)
      << twice;
  const std::string gap = refusal([&] { merge(out, {dir_ / "s0"}); });
  EXPECT_NE(gap.find("merge: 1 of 2 trials missing: ramp60 seed 5 (shard 1/2)"), std::string::npos)
      << gap;
  // A shard of the same trials run with another seed.
  fs::copy(dir_ / "s1", dir_ / "other", fs::copy_options::recursive);
  auto m = nlohmann::json::parse(text_of(dir_ / "other/manifest.json"));
  m["experiment"]["first_seed"] = 6;
  std::ofstream(dir_ / "other/manifest.json") << m.dump();
  const std::string other = refusal([&] { merge(out, {dir_ / "s0", dir_ / "other"}); });
  EXPECT_NE(other.find("the parts are of different experiments: experiment.first_seed: 5 in '" +
                       (dir_ / "s0").string() + "', 6 in '" + (dir_ / "other").string() + "'"),
            std::string::npos)
      << other;
  // The robot config changed between the shards.
  m["experiment"]["first_seed"] = 5;
  m["robot_configs"][0]["sha256"] = std::string(64, '0');
  std::ofstream(dir_ / "other/manifest.json") << m.dump();
  const std::string config = refusal([&] { merge(out, {dir_ / "s0", dir_ / "other"}); });
  EXPECT_NE(config.find("robot_configs \"config/sim.yaml\": sha256 \"" +
                        file_sha256(std::string(RAMP_SOURCE_DIR) + "/config/sim.yaml")),
            std::string::npos)
      << config;
  // A part without its manifest (not written by ramp-sim experiment).
  fs::remove(dir_ / "other/manifest.json");
  const std::string none = refusal([&] { merge(out, {dir_ / "s0", dir_ / "other"}); });
  EXPECT_NE(none.find("manifest.json': missing"), std::string::npos) << none;
  EXPECT_FALSE(fs::exists(out / "trials.csv"));
}

// Polls until `path` holds a header and `rows` complete rows.
bool wait_for_rows(const fs::path& path, std::size_t rows, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    const std::string text = text_of(path);
    if (static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) >= rows + 1) {
      return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

// The experiment killed after its first trial (SIGKILL, one trial at a time)
// keeps that trial's row; a row cut in the middle is dropped; --resume runs
// the rest and leaves the trials.csv of the uninterrupted run.
TEST_F(SimExperimentRun, KilledRunResumesToTheSameTrials) {
  // Three more trials, a simulated second ~18 s under a sanitizer; the
  // appender and the resume read are the same code the runs above go through.
  if (::ramp::test::kSanitized) GTEST_SKIP() << "a killed run of whole trials: native build only";
  const fs::path out = dir_ / "killed";
  std::vector<std::string> argv = args({"--out", out.string(), "--jobs", "1"});
  argv.insert(argv.begin(), RAMP_SIM_BINARY);
  {
    ChildProcess child(argv, (dir_ / "killed.log").string());
    ASSERT_TRUE(wait_for_rows(out / "trials.csv", 1, 120.0)) << text_of(dir_ / "killed.log");
    child.send(SIGKILL);
    while (child.alive()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_TRUE(fs::exists(out / "manifest.json"));
  ASSERT_EQ(deterministic_rows((out / "trials.csv").string()).size(), 1u)
      << "the second trial ended before the kill";
  std::ofstream(out / "trials.csv", std::ios::app) << "short,ramp60,5,go";  // cut by a kill
  ASSERT_EQ(run({"--out", out.string(), "--resume"}), 0);
  EXPECT_EQ(deterministic_rows((out / "trials.csv").string()),
            deterministic_rows((dir_ / "all/trials.csv").string()));
  EXPECT_EQ(text_of(out / "trials.csv").substr(0, 40),
            text_of(dir_ / "all/trials.csv").substr(0, 40));
  // Resumed with other options, it is refused: the trials would not be one experiment's.
  const std::string other = refusal([&] {
    run({"--out", out.string(), "--resume", "--seed", "6"});
  });
  EXPECT_NE(other.find("is of another experiment or shard (experiment.first_seed: 5"),
            std::string::npos)
      << other;
}

std::string shard_of(const std::vector<std::string>& extra = {}) {
  std::vector<std::string> a{"experiment", "--scenario", "s.yaml", "--pipelines",
                             "p1",         "--out",      "o"};
  a.insert(a.end(), extra.begin(), extra.end());
  const Options o = parse_options(a);
  return std::to_string(o.shard_index) + "/" + std::to_string(o.shard_count) + " " + o.shard_from;
}

TEST(SimExperiment, ShardFromTheArrayJob) {
  EXPECT_EQ(shard_of(), "0/1 ");
  {
    // sbatch --array=1-4: tasks 1..4 are shards 0..3.
    test::ScopedEnv id("SLURM_ARRAY_TASK_ID", "3"), count("SLURM_ARRAY_TASK_COUNT", "4"),
        min("SLURM_ARRAY_TASK_MIN", "1");
    EXPECT_EQ(shard_of(), "2/4 SLURM_ARRAY_TASK_ID");
    EXPECT_EQ(shard_of({"--shard", "1/3"}), "1/3 --shard");  // the command line wins
    test::ScopedEnv step("SLURM_ARRAY_TASK_STEP", "2");      // --array=1-7:2
    EXPECT_EQ(shard_of(), "1/4 SLURM_ARRAY_TASK_ID");
    test::ScopedEnv late("SLURM_ARRAY_TASK_ID", "9");
    EXPECT_NE(refusal([] { shard_of(); }).find("SLURM_ARRAY_TASK_ID 9 is not task 0..3"),
              std::string::npos);
  }
  {
    test::ScopedEnv index("JOB_COMPLETION_INDEX", "1");
    EXPECT_NE(refusal([] { shard_of(); }).find("RAMP_SHARD_COUNT is not"), std::string::npos);
    test::ScopedEnv count("RAMP_SHARD_COUNT", "3");
    EXPECT_EQ(shard_of(), "1/3 JOB_COMPLETION_INDEX");
  }
  {
    test::ScopedEnv id("SLURM_ARRAY_TASK_ID", "0");
    EXPECT_NE(refusal([] { shard_of(); }).find("SLURM_ARRAY_TASK_COUNT is not"), std::string::npos);
  }
  EXPECT_NE(refusal([] {
              shard_of({"--shard", "2/2"});
            }).find("--shard: wants I/N"),
            std::string::npos);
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
  ASSERT_TRUE(run_whole_and_in_shards(dir, args));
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
