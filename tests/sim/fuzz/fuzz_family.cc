// Fuzzes the scenario family loader and sampler of ramp-sim: any bytes are a
// family or a ConfigError listing problems, and a family that loads samples
// scenarios that reload from their own text; never a crash, a hang or
// another exception.
#include <cstddef>
#include <cstdint>
#include <string>

#include "app/config/settings.hpp"
#include "app/sim/family.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  ramp::sim::Family family;
  try {
    family = ramp::sim::load_family_text(text, "fuzz_family.yaml");
  } catch (const ramp::app::ConfigError& e) {
    if (e.problems().empty()) __builtin_trap();  // an error must say what is wrong
    return 0;
  }
  for (std::uint64_t seed = 0; seed < 3; ++seed) {
    try {
      const auto s = ramp::sim::sample_family(family, seed);
      // The written sample is a plain scenario that loads to the same one.
      const auto back = ramp::sim::load_scenario_text(s.yaml, "sample.yaml");
      if (ramp::sim::describe_scenario(back) != ramp::sim::describe_scenario(s.scenario))
        __builtin_trap();
      if (s.factors.size() != family.dimensions.size()) __builtin_trap();
    } catch (const ramp::app::ConfigError& e) {
      // A combination the end checks did not meet (a cross-check of two keys).
      if (e.problems().empty()) __builtin_trap();
    }
  }
  return 0;
}
