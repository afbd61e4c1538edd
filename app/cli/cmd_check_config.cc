// `ramp check-config FILE`: validate a configuration and print the effective
// settings, or every problem with its key path.
#include <cstdio>
#include <string>

#include "app/cli/arg_parse.hpp"
#include "app/cli/commands.hpp"
#include "app/config/settings.hpp"

namespace ramp::app {

int cmd_check_config(int argc, char** argv) {
  std::string path;
  CLI::App app(
      "Validate a configuration and print the effective settings (each with its unit "
      "and meaning), or every problem with its key path. Exit 0: valid; 1: invalid.",
      "ramp check-config");
  setup_command(app);
  app.add_option("FILE", path, "the configuration (YAML)")->required();
  if (const auto rc = parse_command_line(app, argc, argv)) return *rc;
  try {
    const Settings settings = load_settings_file(path);
    std::printf("# %s: valid\n%s", path.c_str(), describe_settings(settings).c_str());
    return 0;
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}

}  // namespace ramp::app
