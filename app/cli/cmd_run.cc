// `ramp run --config FILE`: validate the configuration, set up the real-time
// runtime, start the threads, and run until SIGINT/SIGTERM (or --duration-s).
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "app/cli/commands.hpp"
#include "app/config/settings.hpp"
#include "app/runtime/stack.hpp"
#include "ramp/rt/shutdown_signal.hpp"

namespace ramp::app {
namespace {

int usage() {
  std::fprintf(stderr,
               "usage: ramp run --config FILE [--rt off|best-effort|strict] [--duration-s S]\n"
               "                [--status-period-s S]\n");
  return 2;
}

}  // namespace

int cmd_run(int argc, char** argv) {
  std::string config_path;
  std::string rt_override;
  double duration_s = 0.0;
  double status_period_s = 1.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    const char* v = nullptr;
    if (a == "--config" && (v = next())) {
      config_path = v;
    } else if (a == "--rt" && (v = next())) {
      rt_override = v;
    } else if (a == "--duration-s" && (v = next())) {
      duration_s = std::atof(v);
    } else if (a == "--status-period-s" && (v = next())) {
      status_period_s = std::atof(v);
    } else {
      return usage();
    }
  }
  if (config_path.empty()) return usage();

  // Everything is validated before any thread starts.
  Settings settings;
  try {
    std::string overrides;
    if (!rt_override.empty()) overrides = "runtime:\n  rt_mode: " + rt_override + "\n";
    settings = load_settings_file(config_path);
    if (!overrides.empty()) {
      const Settings with_rt = load_settings_text(overrides, "--rt");
      settings.runtime.rt_mode = with_rt.runtime.rt_mode;
    }
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }

  rt::install_shutdown_handlers();
  try {
    Stack stack(settings);
    stack.start();
    std::fprintf(stderr, "ramp: running %s (platform %s); Ctrl-C stops\n", config_path.c_str(),
                 settings.platform.c_str());
    const int rc = stack.run_until_shutdown(duration_s, status_period_s);
    stack.stop();
    std::fprintf(stderr, "ramp: stopped cleanly\n%s", stack.final_report().c_str());
    return rc;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ramp: start-up failed: %s\n", e.what());
    return 1;
  }
}

}  // namespace ramp::app
