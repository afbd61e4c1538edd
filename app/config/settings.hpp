// The effective settings of one ramp process: every section of a config file,
// typed, validated before any thread starts, then const.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/config/platform_rules.hpp"
#include "app/config/runtime_params.hpp"
#include "app/config/tf_params.hpp"
#include "app/record/record_params.hpp"
#include "ramp/core/map/map_params.hpp"
#include "ramp/core/plan/planner_params.hpp"
#include "ramp/hal/can/can_params.hpp"
#include "ramp/hal/lidar/lidar_params.hpp"

namespace ramp::app {

struct Settings {
  Platform platform = Platform::kSimWarthog;
  core::MapParams map;
  core::PlannerParams planner;
  core::VehicleParams vehicle;
  core::RiskParams risk;
  hal::LidarParams lidar;
  hal::CanParams can;
  DdsParams dds;
  TfParams tf;
  WatchdogParams watchdog;
  RuntimeParams runtime;
  FlightRecorderParams flight_recorder;
  RecordParams record;

  template <class V>
  void visit(V& v) {
    v.choice("platform", platform, kPlatformNames,
             "what the file configures: its ceilings (app/config/platform_rules.hpp); a robot "
             "(warthog, husky) sets every key itself, only sim-warthog takes the defaults");
    v.section("map", map);
    v.section("planner", planner);
    v.section("vehicle", vehicle);
    v.section("risk", risk);
    v.section("lidar", lidar);
    v.section("can", can);
    v.section("dds", dds);
    v.section("tf", tf);
    v.section("watchdog", watchdog);
    v.section("runtime", runtime);
    v.section("flight_recorder", flight_recorder);
    v.section("record", record);
  }
};

// Every problem found in a file, one line each: "key.path: found 'X', allowed ...".
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(std::vector<std::string> problems);
  const std::vector<std::string>& problems() const noexcept { return problems_; }

 private:
  std::vector<std::string> problems_;
};

// The text of a configuration file a user writes (a robot config, a
// scenario, a family). ConfigError naming the path when it cannot be opened,
// or when it holds nothing but blanks (a truncated copy or a wrong path, not a
// choice): "<path>: cannot open the <kind> file", "<path>: the file is empty,
// allowed: <allowed>".
std::string read_config_file(const std::string& path, const std::string& kind,
                             const std::string& allowed);

// Struct defaults (the simulated Warthog), with the pipeline preset applied.
// `pipeline`: that pipeline in place of the default one.
Settings default_settings(std::optional<core::Pipeline> pipeline = std::nullopt);
// Parses and validates a YAML file (one document). Keys missing from the file
// keep their defaults where the platform allows it (sim-warthog: tests, the
// bench); a robot platform's file missing a key, unknown keys, wrong types,
// out-of-range values and values beyond the platform's ceilings are errors.
// The preset of the pipeline (planner.pipeline of the file, or `pipeline`
// when given, which then replaces the file's) comes first and the file's keys
// over it, so a key the file sets explicitly wins over the preset.
// Throws ConfigError listing every problem.
Settings load_settings_file(const std::string& path,
                            std::optional<core::Pipeline> pipeline = std::nullopt);
Settings load_settings_text(const std::string& yaml_text, const std::string& origin = "<text>",
                            std::optional<core::Pipeline> pipeline = std::nullopt);
// Applies the preset of s.planner.pipeline (app/config/presets.cc).
void apply_presets(Settings& s);
// The map's parameters with what they take from other sections: the sensor's
// mount height (the shadow's ground where none has been seen around it).
core::MapParams map_params(const Settings& s);
// Every key path of the schema ("map.resolution_m", ...), in schema order.
std::vector<std::string> settings_keys();
// Human-readable "key: value  # unit, description" listing of all settings.
std::string describe_settings(const Settings& settings);

}  // namespace ramp::app
