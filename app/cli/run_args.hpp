// The command line shared by `ramp run` and `ramp replay`.
#pragma once

#include <optional>

#include "app/cli/arg_parse.hpp"
#include "app/cli/run_options.hpp"

namespace ramp::app {

// Adds --config (required), --rt, --duration-s, --status-period-s, --goal,
// --static-pose and --record, stored into `args` as they are parsed.
void add_run_options(CLI::App& app, RunArgs& args);

// Loads args.config_path, applying --rt and --record, and prints any problem. nullopt on
// error. (Defined in cmd_run.cc.)
std::optional<Settings> load_for_run(const RunArgs& args);

}  // namespace ramp::app
