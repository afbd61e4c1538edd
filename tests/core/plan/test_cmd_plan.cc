// `ramp plan` end to end, and the map directory reader's orientation rules.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli/commands.hpp"
#include "app/cli/plan_args.hpp"
#include "app/io/image_io.hpp"
#include "app/io/map_reader.hpp"
#include "ramp/core/plan/planner_params.hpp"

namespace ramp::app {
namespace {

namespace fs = std::filesystem;

// A 40 x 20 m map at 0.2 m, origin (-5, -10): free, with a rock at (20, 0),
// an unknown strip along the top edge and a 20 deg slope layer for x > 25.
fs::path make_map_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("ramp_cmd_plan_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  const int w = 200, h = 100;
  std::vector<std::uint8_t> pgm(std::size_t(w) * h, 254);
  std::vector<float> slope(std::size_t(w) * h, 0.0f);
  for (int r = 0; r < h; ++r) {  // r = 0 is the lowest y
    for (int c = 0; c < w; ++c) {
      const double x = -5.0 + (c + 0.5) * 0.2, y = -10.0 + (r + 0.5) * 0.2;
      const std::size_t top_down = std::size_t(h - 1 - r) * w + c;
      if (std::hypot(x - 20.0, y) < 1.5) pgm[top_down] = 0;
      if (r >= h - 5) pgm[top_down] = 205;
      if (x > 25.0)
        slope[std::size_t(r) * w + c] = static_cast<float>(20.0 * std::numbers::pi / 180.0);
    }
  }
  write_pgm((dir / "map.pgm").string(), w, h, pgm);
  write_npy((dir / "slope.npy").string(), h, w, slope);
  std::ofstream(dir / "map.yaml") << "image: map.pgm\nresolution: 0.2\norigin: [-5.0, -10.0, 0.0]\n"
                                     "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  return dir;
}

// The settings `ramp plan` would plan with for these arguments (no planning).
Settings plan_settings_for(std::vector<std::string> args) {
  args.insert(args.begin(), "plan");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  CLI::App app("test", "ramp plan");
  setup_command(app);
  PlanArgs a;
  add_plan_options(app, a);
  app.parse(static_cast<int>(argv.size()), argv.data());
  return plan_settings(a);
}

// A config that sets the keys the pipeline preset also sets.
fs::path write_config(const fs::path& dir, const std::string& planner_keys) {
  const fs::path path = dir / "plan_config.yaml";
  std::ofstream(path) << "planner:\n" << planner_keys;
  return path;
}

int run_plan(std::vector<std::string> args) {
  args.insert(args.begin(), "plan");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  return cmd_plan(static_cast<int>(argv.size()), argv.data());
}

TEST(MapReader, ImageTopRowIsHighestYAndNpyRowZeroIsLowestY) {
  const fs::path dir = make_map_dir("reader");
  MapDirInfo info;
  const core::TerrainMap m = read_map_dir(dir.string(), &info);
  EXPECT_TRUE(info.has_slope);
  ASSERT_EQ(m.width, 200);
  ASSERT_EQ(m.height, 100);
  EXPECT_DOUBLE_EQ(m.origin_x_m, -5.0);
  EXPECT_DOUBLE_EQ(m.origin_y_m, -10.0);
  EXPECT_EQ(m.state[m.index(10, 99)], core::CellState::kUnknown);  // top strip: highest rows
  EXPECT_EQ(m.state[m.index(10, 0)], core::CellState::kFree);
  EXPECT_EQ(m.state[m.index(125, 50)], core::CellState::kOccupied);  // (20, 0)
  EXPECT_NEAR(m.slope_rad[m.index(190, 0)], 20.0 * std::numbers::pi / 180.0, 1e-6);
  EXPECT_FLOAT_EQ(m.slope_rad[m.index(10, 0)], 0.0f);
}

TEST(MapReader, MissingFilesAreErrorsNamingThePath) {
  try {
    read_map_dir("/nonexistent/ramp/map");
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("map.yaml"), std::string::npos);
  }
}

TEST(CmdPlan, WritesCsvAndPng) {
  const fs::path dir = make_map_dir("plan");
  const fs::path csv = dir / "plan.csv";
  const int rc = run_plan({"--map", dir.string(), "--start", "0,0,0", "--goal", "30,0", "--out",
                           csv.string(), "--samples", "512", "--iterations", "20", "--seed", "3"});
  EXPECT_EQ(rc, 0);
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "t,x,y,yaw,v,omega,v_left,v_right,cell,slope");
  int rows = 0, occupied = 0;
  std::string line;
  while (std::getline(in, line)) {
    ++rows;
    if (line.find(",occupied,") != std::string::npos) ++occupied;
  }
  EXPECT_EQ(rows, 201);  // 10 s at 20 Hz, plus the start
  EXPECT_EQ(occupied, 0);
  EXPECT_TRUE(fs::exists(dir / "plan.png"));
  EXPECT_GT(fs::file_size(dir / "plan.png"), 1000u);
}

TEST(CmdPlan, EveryPipelineRuns) {
  const fs::path dir = make_map_dir("pipelines");
  for (const char* p : {"p1", "p2", "p3", "ramp"}) {
    const fs::path csv = dir / (std::string(p) + ".csv");
    EXPECT_EQ(run_plan({"--map", dir.string(), "--start", "0,0,0", "--goal", "30,0", "--out",
                        csv.string(), "--pipeline", p, "--samples", "256", "--iterations", "5",
                        "--alpha", "25"}),
              0)
        << p;
  }
}

TEST(CmdPlan, EveryReadingRuns) {
  const fs::path dir = make_map_dir("readings");
  for (const auto& [name, reading] : core::kCostReadingNames) {
    const fs::path csv = dir / (std::string(name) + ".csv");
    EXPECT_EQ(run_plan({"--map", dir.string(), "--start", "0,0,0", "--goal", "30,0", "--out",
                        csv.string(), "--reading", std::string(name), "--samples", "256",
                        "--iterations", "5"}),
              0)
        << name;
  }
  EXPECT_EQ(run_plan({"--map", dir.string(), "--start", "0,0,0", "--goal", "30,0", "--out",
                      (dir / "x.csv").string(), "--reading", "squared"}),
            2);
}

TEST(CmdPlan, UsageErrors) {
  EXPECT_EQ(run_plan({"--map", "x"}), 2);
  EXPECT_EQ(run_plan({"--map", "x", "--start", "0,0", "--goal", "1,1", "--out", "o.csv"}), 2);
  EXPECT_EQ(run_plan({"--map", "x", "--start", "0,0,0", "--goal", "1,1", "--out", "o.csv",
                      "--pipeline", "p9"}),
            2);
  EXPECT_EQ(run_plan({"--map", "/nonexistent", "--start", "0,0,0", "--goal", "1,1", "--out",
                      "/tmp/ramp_o.csv"}),
            1);
}

// The defect of issue 11: the preset was applied again after the file was
// read, so planner.cost, unknown_space and risk_constraints from --config
// were lost. An explicit key wins over the preset, with or without --pipeline.
TEST(CmdPlan, ExplicitConfigKeysWinOverThePipelinePreset) {
  const fs::path dir = make_map_dir("preset_keys");
  const std::vector<std::string> required = {
      "--map",  dir.string(), "--start", "0,0,0",
      "--goal", "30,0",       "--out",   (dir / "p.csv").string()};
  const auto with = [&](std::vector<std::string> extra) {
    extra.insert(extra.begin(), required.begin(), required.end());
    return plan_settings_for(extra);
  };
  const fs::path cfg = write_config(
      dir,
      "  pipeline: ramp\n  cost: min_time\n  unknown_space: free\n  risk_constraints: false\n");
  const Settings s = with({"--config", cfg.string()});
  EXPECT_EQ(s.planner.pipeline, core::Pipeline::kRamp);
  EXPECT_EQ(s.planner.cost, core::CostKind::kMinTime);
  EXPECT_EQ(s.planner.unknown_space, core::UnknownSpace::kFree);
  EXPECT_FALSE(s.planner.risk_constraints);

  // --pipeline replaces the file's pipeline: its preset for the keys the file
  // leaves out, the file's keys where it sets them.
  const fs::path only_cost = write_config(dir, "  pipeline: p1\n  cost: ramp\n");
  const Settings p2 = with({"--config", only_cost.string(), "--pipeline", "p2"});
  EXPECT_EQ(p2.planner.pipeline, core::Pipeline::kP2);
  EXPECT_EQ(p2.planner.cost, core::CostKind::kRamp);                       // the file's
  EXPECT_EQ(p2.planner.unknown_space, core::UnknownSpace::kImpenetrable);  // p2's preset
  EXPECT_FALSE(p2.planner.risk_constraints);                               // p2's preset
  EXPECT_EQ(p2.map.method, core::MapMethod::kRaytrace);                    // p2's preset

  // Without a file the preset decides everything.
  const Settings p3 = with({"--pipeline", "p3"});
  EXPECT_EQ(p3.planner.cost, core::CostKind::kMinTime);
  EXPECT_EQ(p3.planner.unknown_space, core::UnknownSpace::kImpenetrable);
  const Settings ramp = with({});
  EXPECT_EQ(ramp.planner.cost, core::CostKind::kRamp);
  EXPECT_EQ(ramp.planner.unknown_space, core::UnknownSpace::kCosted);
  EXPECT_TRUE(ramp.planner.risk_constraints);
}

// The same through the command: it plans with, and prints, the file's keys.
TEST(CmdPlan, PrintsTheEffectiveCostOfTheConfig) {
  const fs::path dir = make_map_dir("preset_print");
  const fs::path cfg = write_config(dir, "  cost: min_time\n  unknown_space: impenetrable\n");
  ::testing::internal::CaptureStdout();
  const int rc = run_plan({"--map", dir.string(), "--start", "0,0,0", "--goal", "30,0", "--out",
                           (dir / "p.csv").string(), "--config", cfg.string(), "--samples", "256",
                           "--iterations", "3"});
  const std::string out = ::testing::internal::GetCapturedStdout();
  EXPECT_EQ(rc, 0);
  EXPECT_NE(out.find("pipeline ramp (cost min_time, unknown space impenetrable, risk "
                     "constraints on,"),
            std::string::npos)
      << out;
}

}  // namespace
}  // namespace ramp::app
