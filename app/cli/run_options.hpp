// Command-line parsing shared by `ramp run` and `ramp replay`.
#pragma once

#include <optional>
#include <string>

#include "app/runtime/stack.hpp"

namespace ramp::app {

struct RunArgs {
  std::string config_path;
  std::string rt_override;
  double duration_s = 0.0;
  double status_period_s = 1.0;
  std::string record_path;  // --record: overrides record.path
  StackOptions stack;
};

// Runs a Stack built from settings until shutdown; prints status and the
// final report. Returns the exit status.
int run_stack(const Settings& settings, const RunArgs& args);

}  // namespace ramp::app
