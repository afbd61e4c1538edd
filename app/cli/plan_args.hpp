// The command line of `ramp plan` (run in app/cli/cmd_plan.cc). A new option
// is a field here, a line in add_plan_options() and, when it overrides a
// setting, a line in plan_settings().
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "app/cli/arg_parse.hpp"
#include "app/config/settings.hpp"

namespace ramp::app {

struct PlanArgs {
  std::string map_dir, out_csv, config;
  std::string out_png;            // empty: PLAN.png next to the CSV
  std::array<double, 3> start{};  // x_m, y_m, yaw_rad
  std::array<double, 2> goal{};   // x_m, y_m
  double speed_mps = 0.0;         // on both wheels at the start
  int iterations = 50;            // an offline plan has time to converge from rest
  std::optional<core::Pipeline> pipeline;
  std::optional<core::CostReading> reading;
  std::optional<double> alpha;
  std::optional<int> samples, threads;
  std::optional<std::uint64_t> seed;
};

void add_plan_options(CLI::App& app, PlanArgs& args);

// The settings of one plan: the config (or the defaults) read over the preset
// of --pipeline (default: the file's planner.pipeline), so a key the file sets
// (planner.cost, unknown_space, risk_constraints) wins over the preset; then
// the planner options of the command line. Throws ConfigError.
Settings plan_settings(const PlanArgs& args);

}  // namespace ramp::app
