// Fuzzes the scenario loader of ramp-sim: any bytes are a valid scenario or a
// ConfigError listing problems; never a crash, a hang or another exception.
#include <cstddef>
#include <cstdint>
#include <string>

#include "app/config/settings.hpp"
#include "app/sim/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto s = ramp::sim::load_scenario_text(text, "fuzz_scenario.yaml");
    (void)ramp::sim::describe_scenario(s);
  } catch (const ramp::app::ConfigError& e) {
    if (e.problems().empty()) __builtin_trap();  // an error must say what is wrong
  }
  return 0;
}
