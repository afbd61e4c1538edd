// Robot settings written back as a YAML config file, by walking the same
// visit() schema that reads them: the hardware-in-the-loop bench hands the
// unmodified `ramp run --config FILE` exactly the settings SIL runs with.
// Configuration time only.
#pragma once

#include <string>

#include "app/config/settings.hpp"

namespace ramp::sim {

// Every key of `settings`, nested as the schema nests them; reading the text
// back (app::load_settings_text) gives the same settings.
[[nodiscard]] std::string settings_to_yaml(const app::Settings& settings);

}  // namespace ramp::sim
