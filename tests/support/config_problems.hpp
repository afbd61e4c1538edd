// The problems a configuration text is refused with (empty when it loads),
// and whether one of them says something: the settings tests' one reader.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "app/config/settings.hpp"

namespace ramp::test {

inline std::vector<std::string> config_problems(const std::string& yaml) {
  try {
    (void)app::load_settings_text(yaml, "test.yaml");
  } catch (const app::ConfigError& e) {
    return e.problems();
  }
  return {};
}

inline bool any_contains(const std::vector<std::string>& lines, const std::string& needle) {
  return std::any_of(lines.begin(), lines.end(),
                     [&](const std::string& l) { return l.find(needle) != std::string::npos; });
}

}  // namespace ramp::test
