// `ramp check-config FILE`: validate a configuration and print the effective
// settings, or every problem with its key path.
#include <cstdio>

#include "app/cli/commands.hpp"
#include "app/config/settings.hpp"

namespace ramp::app {

int cmd_check_config(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: ramp check-config FILE\n");
    return 2;
  }
  try {
    const Settings settings = load_settings_file(argv[1]);
    std::printf("# %s: valid\n%s", argv[1], describe_settings(settings).c_str());
    return 0;
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}

}  // namespace ramp::app
