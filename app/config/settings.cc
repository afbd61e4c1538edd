// Loading, validating and printing Settings. Everything here runs before any
// thread starts and may throw.
#include "app/config/settings.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "app/config/dds_security_check.hpp"
#include "app/config/platform_rules.hpp"
#include "app/config/schema_yaml.hpp"

namespace ramp::app {
namespace {

using schema::show;

// A robot's file sets every key itself: a key left out would take the
// simulated Warthog's value (5 m/s, its body, its sensor) on a real robot.
void robot_keys_set(const YAML::Node& root, const Settings& s, std::vector<std::string>& problems) {
  const std::string platform(core::choice_name(kPlatformNames, s.platform));
  if (!platform_limits(s.platform).sets_every_key) {
    // A real CAN bus is a robot's: a file driving one names its platform.
    if (s.can.transport == hal::CanTransportKind::kSocketCan &&
        schema::has_key(root, "can.transport")) {
      problems.push_back("can.transport: found 'socketcan', allowed: 'seqpacket' for platform " +
                         platform + " (a real CAN bus is a robot's: set platform to it)");
    }
    return;
  }
  const auto& preset = preset_keys();
  for (const auto& key : settings_keys()) {
    if (std::find(preset.begin(), preset.end(), key) != preset.end()) continue;
    if (schema::has_key(root, key)) continue;
    problems.push_back(key + ": missing, allowed: a value set in the file (platform " + platform +
                       " is a robot: only sim-warthog takes the defaults)");
  }
}

// Rules that involve more than one key.
void cross_check(const Settings& s, std::vector<std::string>& problems) {
  const auto& g = s.map.ground;
  if (g.obstacle_min_height_m >= g.obstacle_max_height_m) {
    problems.push_back("map.ground.obstacle_min_height_m: found '" + show(g.obstacle_min_height_m) +
                       "', allowed: below map.ground.obstacle_max_height_m (" +
                       show(g.obstacle_max_height_m) + ")");
  }
  const double cells = s.map.size_m / s.map.resolution_m;
  if (cells > 4000.0) {
    problems.push_back("map.size_m: found '" + show(s.map.size_m) +
                       "', allowed: at most 4000 cells " + "a side at map.resolution_m " +
                       show(s.map.resolution_m));
  }
  if (s.lidar.min_range_m >= s.lidar.max_range_m) {
    problems.push_back("lidar.min_range_m: found '" + show(s.lidar.min_range_m) +
                       "', allowed: below lidar.max_range_m (" + show(s.lidar.max_range_m) + ")");
  }
  if (s.risk.turn_slope_min_deg > s.risk.max_slope_deg) {
    problems.push_back("risk.turn_slope_min_deg: found '" + show(s.risk.turn_slope_min_deg) +
                       "', allowed: at most risk.max_slope_deg (" + show(s.risk.max_slope_deg) +
                       ")");
  }
  // The rollouts check the robot's centre against cells grown by the
  // footprint, and the corner circles where they are on: a footprint narrower
  // or shorter than the robot lets its sides brush what the plan passes even
  // driving straight, or its front meet what it brakes for.
  const auto& pl = s.planner;
  const bool corners = pl.footprint_corner_radius_m > 0.0;
  const double reach_y_m =
      std::max(pl.footprint_radius_m,
               corners ? pl.footprint_corner_y_m + pl.footprint_corner_radius_m : 0.0);
  const double reach_x_m =
      std::max(pl.footprint_radius_m,
               corners ? pl.footprint_corner_x_m + pl.footprint_corner_radius_m : 0.0);
  const std::string covered_by =
      corners ? " (covered: " + show(reach_y_m) + " across, " + show(reach_x_m) +
                    " along, the larger of footprint_radius_m and footprint_corner_y_m / _x_m + "
                    "footprint_corner_radius_m)"
              : "";
  if (reach_y_m < 0.5 * s.vehicle.width_m) {
    problems.push_back("planner.footprint_radius_m: found '" + show(pl.footprint_radius_m) +
                       "', allowed: at least half of vehicle.width_m (" +
                       show(0.5 * s.vehicle.width_m) + "), or corner circles that reach it" +
                       covered_by);
  }
  if (reach_x_m < 0.5 * s.vehicle.length_m) {
    problems.push_back("planner.footprint_radius_m: found '" + show(pl.footprint_radius_m) +
                       "', allowed: at least half of vehicle.length_m (" +
                       show(0.5 * s.vehicle.length_m) + "), or corner circles that reach it" +
                       covered_by);
  }
  // The braking bound into the sensor's shadow reads the map's shadow layer.
  if (pl.unknown_stop_m > 0.0 && !(s.map.shadow_range_m > 0.0)) {
    problems.push_back("planner.unknown_stop_m: found '" + show(pl.unknown_stop_m) +
                       "', allowed: 0 unless map.shadow_range_m > 0 (the shadow it bounds "
                       "braking into; found '" +
                       show(s.map.shadow_range_m) + "')");
  }
  const double steps = s.planner.horizon_s * s.planner.rate_hz;
  if (std::abs(steps - std::round(steps)) > 1e-6 || steps > 2000) {
    problems.push_back("planner.horizon_s: found '" + show(s.planner.horizon_s) +
                       "', allowed: a whole number of planner periods (1/rate_hz), at most 2000");
  }
  if (s.dds.odom_frame_id.empty() || s.dds.odom_frame_id == s.dds.base_frame_id) {
    problems.push_back("dds.odom_frame_id: found '" + s.dds.odom_frame_id +
                       "', allowed: a frame name other than dds.base_frame_id ('" +
                       s.dds.base_frame_id + "')");
  }
  check_dds_security(s.dds, problems);
  check_record(s.record, s.dds.enabled, "record.path", problems);
  check_tf(s.tf, s.dds, problems);
  check_platform_limits(s, problems);
}

}  // namespace

ConfigError::ConfigError(std::vector<std::string> problems)
    : std::runtime_error([&] {
        std::string all = "invalid configuration:";
        for (const auto& p : problems) all += "\n  " + p;
        return all;
      }()),
      problems_(std::move(problems)) {}

Settings default_settings(std::optional<core::Pipeline> pipeline) {
  Settings s;
  if (pipeline) s.planner.pipeline = *pipeline;
  apply_presets(s);
  return s;
}

Settings load_settings_text(const std::string& yaml_text, const std::string& origin,
                            std::optional<core::Pipeline> pipeline) {
  std::vector<std::string> problems;
  Settings s;
  try {
    const YAML::Node root = schema::parse_document(yaml_text, problems);
    schema::read_document(root, s, problems);
    if (problems.empty()) {
      // The preset of the file's pipeline first, then the file over it, so an
      // explicit key (planner.cost, ...) wins over the preset.
      Settings preset;
      preset.planner.pipeline = pipeline.value_or(s.planner.pipeline);
      apply_presets(preset);
      schema::read_document(root, preset, problems);
      if (pipeline) preset.planner.pipeline = *pipeline;
      s = preset;
      robot_keys_set(root, s, problems);
      // Rules between keys judge the file's values, not defaults it left out.
      if (problems.empty()) cross_check(s, problems);
    }
  } catch (const YAML::Exception& e) {
    // Anything yaml-cpp throws while the schema walks the tree (a conversion
    // of an odd node) is a problem of the file, never an abort.
    problems.push_back("unreadable YAML: " + e.msg + schema::where_in_file(e.mark));
  }
  if (!problems.empty()) {
    schema::cap_problems(problems);
    for (auto& p : problems) p = origin + ": " + p;
    throw ConfigError(std::move(problems));
  }
  return s;
}

std::string read_config_file(const std::string& path, const std::string& kind,
                             const std::string& allowed) {
  std::ifstream in(path);
  if (!in) throw ConfigError({path + ": cannot open the " + kind + " file"});
  std::stringstream text;
  text << in.rdbuf();
  if (text.str().find_first_not_of(" \t\r\n") == std::string::npos) {
    throw ConfigError({path + ": the file is empty, allowed: " + allowed});
  }
  return text.str();
}

Settings load_settings_file(const std::string& path, std::optional<core::Pipeline> pipeline) {
  // An empty text is "all defaults" for overrides (load_settings_text), but an
  // empty robot config file is refused.
  return load_settings_text(
      read_config_file(path, "configuration", "a mapping of sections (see config/)"), path,
      pipeline);
}

std::vector<std::string> settings_keys() { return schema::keys_of<Settings>(); }

std::string describe_settings(const Settings& settings) { return schema::describe(settings); }

}  // namespace ramp::app
