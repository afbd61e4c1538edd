// Scenarios for the bench tests: the shipped files, adjusted in code.
#pragma once

#include <cstdlib>
#include <string>

#include "app/config/settings.hpp"
#include "app/sim/scenario.hpp"

namespace ramp::sim::test {

inline std::string scenario_path(const std::string& name) {
  return std::string(RAMP_SOURCE_DIR) + "/config/scenarios/" + name + ".yaml";
}
inline Scenario shipped(const std::string& name) { return load_scenario_file(scenario_path(name)); }

// Flat ground, no hill, no structures: obstacles are placed by the test.
inline Scenario flat_ground() {
  Scenario s = shipped("hill30");
  s.terrain.hill_height_m = 0.0;
  s.rocks.count = 0;
  s.structures.count = 0;
  return s;
}

// The first problem a scenario text is refused for ("" when it loads).
inline std::string first_problem(const std::string& yaml) {
  try {
    (void)load_scenario_text(yaml, "t.yaml");
  } catch (const app::ConfigError& e) {
    return e.problems().front();
  }
  return "";
}

// An environment variable set for one scope (the shard of an array job).
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) { setenv(name, value, 1); }
  ~ScopedEnv() { unsetenv(name_); }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
};

}  // namespace ramp::sim::test
