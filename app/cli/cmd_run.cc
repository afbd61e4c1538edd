// `ramp run --config FILE`: validate the configuration, set up the real-time
// runtime, start the threads, and run until SIGINT/SIGTERM (or --duration-s).
#include <cstdio>
#include <cstdlib>
#include <string>

#include "app/cli/arg_parse.hpp"
#include "app/cli/commands.hpp"
#include "app/cli/run_options.hpp"
#include "app/config/settings.hpp"

namespace ramp::app {
namespace {

int usage() {
  std::fprintf(stderr,
               "usage: ramp run --config FILE [--rt off|best-effort|strict] [--duration-s S]\n"
               "                [--status-period-s S] [--goal X,Y] [--static-pose X,Y,YAW]\n"
               "                [--no-can]\n");
  return 2;
}

}  // namespace

// Parses the options common to run and replay; unknown ones go to `extra`.
bool parse_run_args(int argc, char** argv, RunArgs& args,
                    bool (*extra)(const std::string&, const char*, void*), void* ctx) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : nullptr;
    double n[3];
    if (a == "--no-can") {
      args.stack.use_can = false;
      continue;
    }
    if (v == nullptr) return false;
    ++i;
    if (a == "--config") {
      args.config_path = v;
    } else if (a == "--rt") {
      args.rt_override = v;
    } else if (a == "--duration-s") {
      args.duration_s = std::atof(v);
    } else if (a == "--status-period-s") {
      args.status_period_s = std::atof(v);
    } else if (a == "--goal" && parse_number_list(v, n, 2)) {
      args.stack.goal = Goal{n[0], n[1]};
    } else if (a == "--static-pose" && parse_number_list(v, n, 3)) {
      args.stack.static_pose = PlanarPose{n[0], n[1], n[2]};
    } else if (extra == nullptr || !extra(a, v, ctx)) {
      return false;
    }
  }
  return !args.config_path.empty();
}

// Loads the config, applying --rt, and reports problems. nullopt on error.
std::optional<Settings> load_for_run(const RunArgs& args) {
  try {
    Settings s = load_settings_file(args.config_path);
    if (!args.rt_override.empty()) {
      s.runtime.rt_mode =
          load_settings_text("runtime:\n  rt_mode: " + args.rt_override + "\n", "--rt")
              .runtime.rt_mode;
    }
    return s;
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return std::nullopt;
  }
}

int cmd_run(int argc, char** argv) {
  RunArgs args;
  args.stack.stop_at_end_of_recording = false;
  if (!parse_run_args(argc, argv, args, nullptr, nullptr)) return usage();
  const auto settings = load_for_run(args);
  if (!settings) return 1;
  return run_stack(*settings, args);
}

}  // namespace ramp::app
