// ramp-sim: the MuJoCo test bench. `ramp-sim --help` lists the commands.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "app/config/settings.hpp"
#include "app/sim/commands.hpp"

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  try {
    return ramp::sim::dispatch(args);
  } catch (const ramp::app::ConfigError& e) {
    std::fprintf(stderr, "ramp-sim: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ramp-sim: %s\n", e.what());
    return 1;
  }
}
