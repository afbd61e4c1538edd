// `ramp run --config FILE`: validate the configuration, set up the real-time
// runtime, start the threads, and run until SIGINT/SIGTERM (or --duration-s).
#include <cstdio>
#include <string>

#include "app/cli/commands.hpp"
#include "app/cli/run_args.hpp"
#include "app/cli/run_options.hpp"
#include "app/config/settings.hpp"

namespace ramp::app {

std::optional<Settings> load_for_run(const RunArgs& args) {
  try {
    Settings s = load_settings_file(args.config_path);
    if (!args.rt_override.empty()) {
      s.runtime.rt_mode =
          load_settings_text("runtime:\n  rt_mode: " + args.rt_override + "\n", "--rt")
              .runtime.rt_mode;
    }
    if (!args.record_path.empty()) {
      s.record.path = args.record_path;
      std::vector<std::string> problems;
      check_record(s.record, s.dds.enabled, "--record", problems);
      if (!problems.empty()) throw ConfigError(problems);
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
  CLI::App app(
      "Start the robot stack: validate the configuration, set up the real-time runtime, "
      "start the threads and run until SIGINT/SIGTERM (or --duration-s).",
      "ramp run");
  setup_command(app);
  add_run_options(app, args);
  app.add_flag_callback(
      "--no-can", [&args] { args.stack.use_can = false; },
      "compute and count the wheel commands, send none");
  if (const auto rc = parse_command_line(app, argc, argv)) return *rc;
  const auto settings = load_for_run(args);
  if (!settings) return 1;
  return run_stack(*settings, args);
}

}  // namespace ramp::app
