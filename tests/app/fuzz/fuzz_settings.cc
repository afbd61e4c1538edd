// Fuzzes the configuration loader: any bytes are either valid settings or a
// ConfigError listing problems; never a crash, a hang or another exception.
#include <cstddef>
#include <cstdint>
#include <string>

#include "app/config/settings.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto s = ramp::app::load_settings_text(text, "fuzz.yaml");
    (void)ramp::app::describe_settings(s);
  } catch (const ramp::app::ConfigError& e) {
    if (e.problems().empty()) __builtin_trap();  // an error must say what is wrong
  }
  return 0;
}
