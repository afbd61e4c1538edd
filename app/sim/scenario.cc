#include "app/sim/scenario.hpp"

#include <cmath>
#include <numbers>

#include "app/config/schema_yaml.hpp"
#include "app/config/settings.hpp"
#include "app/sim/terrain_profile.hpp"
#include "app/sim/terrain_scan.hpp"

namespace ramp::sim {
namespace {

using app::schema::show;

// The terrain kinds' own rules, and a bound on the grid: a fuzzed extent or
// a near-zero slope must not ask for unbounded memory.
void cross_check_terrain(const TerrainParams& t, std::vector<std::string>& problems) {
  const bool generated = t.heightmap_file.empty();
  if (!generated && t.kind != TerrainKind::kProfile) {
    problems.push_back("terrain.heightmap_file: found '" + t.heightmap_file +
                       "', allowed: empty when terrain.kind is not profile");
  }
  if (generated && terrain_grid_samples(t) > static_cast<double>(kMaxTerrainSamples)) {
    problems.push_back("terrain.resolution_m: found '" + show(t.resolution_m) +
                       "', allowed: a grid of at most " + show(kMaxTerrainSamples) +
                       " samples (this extent, " + show(terrain_end_x_m(t) + kMarginBehindStart_m) +
                       " x " + show(t.width_m) + " m, needs " + show(terrain_grid_samples(t)) +
                       ")");
  }
  const double x_end = terrain_end_x_m(t);
  if (t.kind == TerrainKind::kDitch && t.ditch_x_m > x_end) {
    problems.push_back("terrain.ditch_x_m: found '" + show(t.ditch_x_m) +
                       "', allowed: on the terrain [0, " + show(x_end) + "]");
  }
  if (t.kind == TerrainKind::kSaddle && t.saddle_drop_m > t.hill_height_m) {
    problems.push_back("terrain.saddle_drop_m: found '" + show(t.saddle_drop_m) +
                       "', allowed: at most terrain.hill_height_m (" + show(t.hill_height_m) + ")");
  }
  if (t.kind == TerrainKind::kRough) {
    if (t.rough_wavelength_min_m > t.rough_wavelength_max_m) {
      problems.push_back("terrain.rough_wavelength_min_m: found '" +
                         show(t.rough_wavelength_min_m) +
                         "', allowed: at most terrain.rough_wavelength_max_m (" +
                         show(t.rough_wavelength_max_m) + ")");
    }
    if (t.rough_wavelength_min_m < 2 * t.resolution_m) {
      problems.push_back("terrain.rough_wavelength_min_m: found '" +
                         show(t.rough_wavelength_min_m) +
                         "', allowed: at least 2 x terrain.resolution_m (" +
                         show(2 * t.resolution_m) + "): a shorter wave falls between samples");
    }
  }
  if (t.kind == TerrainKind::kScan) {
    if (t.scan_file.empty()) {
      problems.push_back(
          "terrain.scan_file: found '', allowed: a KITTI .bin scan when "
          "terrain.kind is scan");
    }
    if (t.scan_label_file.empty()) {
      problems.push_back(
          "terrain.scan_label_file: found '', allowed: the scan's .label file "
          "when terrain.kind is scan");
    }
    std::vector<std::uint32_t> classes;
    if (!parse_ground_classes(t.scan_ground_classes, classes)) {
      problems.push_back("terrain.scan_ground_classes: found '" + t.scan_ground_classes +
                         "', allowed: class ids in [0, 65535] separated by spaces or commas");
    }
  }
}

void cross_check(const Scenario& s, std::vector<std::string>& problems) {
  const auto& r = s.rocks;
  if (r.size_min_m > r.size_max_m) {
    problems.push_back("rocks.size_min_m: found '" + show(r.size_min_m) +
                       "', allowed: at most rocks.size_max_m (" + show(r.size_max_m) + ")");
  }
  if (r.from_crest_m > r.to_crest_m) {
    problems.push_back("rocks.from_crest_m: found '" + show(r.from_crest_m) +
                       "', allowed: at most rocks.to_crest_m (" + show(r.to_crest_m) + ")");
  }
  const auto& t = s.terrain;
  if (t.heightmap_file.empty() && t.slope_deg <= 0.0 && t.hill_height_m > 0.0) {
    problems.push_back("terrain.slope_deg: found '" + show(t.slope_deg) +
                       "', allowed: above 0 when terrain.hill_height_m is above 0");
  }
  if (std::abs(s.goal.y_m) > t.width_m / 2) {
    problems.push_back("goal.y_m: found '" + show(s.goal.y_m) +
                       "', allowed: within the terrain (|y| <= " + show(t.width_m / 2) + ")");
  }
  const double x_end = terrain_end_x_m(t);
  if (t.heightmap_file.empty() && (s.goal.x_m < 0.0 || s.goal.x_m > x_end)) {
    problems.push_back("goal.x_m: found '" + show(s.goal.x_m) + "', allowed: on the terrain [0, " +
                       show(x_end) + "]");
  }
  cross_check_terrain(t, problems);
}

}  // namespace

double slope_length_m(const TerrainParams& t) noexcept {
  if (t.hill_height_m <= 0.0 || t.slope_deg <= 0.0) return 0.0;
  return t.hill_height_m / std::tan(t.slope_deg * std::numbers::pi / 180.0);
}
double crest_x_m(const TerrainParams& t) noexcept { return t.runup_m + slope_length_m(t); }
double plateau_end_x_m(const TerrainParams& t) noexcept { return crest_x_m(t) + t.plateau_m; }
double hill_end_x_m(const TerrainParams& t) noexcept {
  if (t.kind == TerrainKind::kSaddle) return plateau_end_x_m(t) + slope_length_m(t);
  return plateau_end_x_m(t);
}
double terrain_end_x_m(const TerrainParams& t) noexcept { return hill_end_x_m(t) + t.beyond_m; }
double feature_x_m(const TerrainParams& t) noexcept {
  return t.kind == TerrainKind::kDitch ? t.ditch_x_m : crest_x_m(t);
}

Scenario load_scenario_text(const std::string& yaml_text, const std::string& origin) {
  std::vector<std::string> problems;
  Scenario s;
  try {
    const YAML::Node root = app::schema::parse_document(yaml_text, problems);
    app::schema::read_document(root, s, problems);
    if (problems.empty()) cross_check(s, problems);
  } catch (const YAML::Exception& e) {
    problems.push_back("unreadable YAML: " + e.msg);
  }
  if (!problems.empty()) {
    app::schema::cap_problems(problems);
    for (auto& p : problems) p = origin + ": " + p;
    throw app::ConfigError(std::move(problems));
  }
  return s;
}

Scenario load_scenario_file(const std::string& path) {
  return load_scenario_text(
      app::read_config_file(path, "scenario", "a scenario (see config/scenarios/)"), path);
}

std::string describe_scenario(const Scenario& s) { return app::schema::describe(s); }

}  // namespace ramp::sim
