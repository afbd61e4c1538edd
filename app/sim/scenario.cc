#include "app/sim/scenario.hpp"

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "app/config/schema_yaml.hpp"
#include "app/config/settings.hpp"

namespace ramp::sim {
namespace {

using app::schema::show;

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
  const double x_end = plateau_end_x_m(t) + t.beyond_m;
  if (t.heightmap_file.empty() && (s.goal.x_m < 0.0 || s.goal.x_m > x_end)) {
    problems.push_back("goal.x_m: found '" + show(s.goal.x_m) + "', allowed: on the terrain [0, " +
                       show(x_end) + "]");
  }
}

}  // namespace

double slope_length_m(const TerrainParams& t) noexcept {
  if (t.hill_height_m <= 0.0 || t.slope_deg <= 0.0) return 0.0;
  return t.hill_height_m / std::tan(t.slope_deg * std::numbers::pi / 180.0);
}
double crest_x_m(const TerrainParams& t) noexcept { return t.runup_m + slope_length_m(t); }
double plateau_end_x_m(const TerrainParams& t) noexcept { return crest_x_m(t) + t.plateau_m; }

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
  std::ifstream in(path);
  if (!in) throw app::ConfigError({path + ": cannot open the scenario file"});
  std::stringstream text;
  text << in.rdbuf();
  if (text.str().find_first_not_of(" \t\r\n") == std::string::npos) {
    throw app::ConfigError(
        {path + ": the file is empty, allowed: a scenario (see config/scenarios/)"});
  }
  return load_scenario_text(text.str(), path);
}

std::string describe_scenario(const Scenario& s) { return app::schema::describe(s); }

}  // namespace ramp::sim
