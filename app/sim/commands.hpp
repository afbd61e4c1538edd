// The ramp-sim commands (main.cc's table), each taking the parsed options
// (options.hpp) and returning the exit status. Configuration errors throw
// app::ConfigError.
#pragma once

#include "app/sim/options.hpp"

namespace ramp::sim {

int check_scenario_command(const Options& o);  // cmd_run.cc
int run_command(const Options& o);             // cmd_run.cc
int run_hil_command(const Options& o);         // cmd_hil.cc

}  // namespace ramp::sim
