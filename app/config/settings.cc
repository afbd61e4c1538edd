// Loading, validating and printing Settings. Everything here runs before any
// thread starts and may throw.
#include "app/config/settings.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <type_traits>

namespace ramp::app {
namespace {

std::string join(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

template <class T>
std::string show(T v) {
  std::ostringstream s;
  if constexpr (std::is_same_v<T, bool>) {
    s << (v ? "true" : "false");
  } else {
    s << v;
  }
  return s.str();
}

std::string scalar_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  if (n.IsSequence()) return "<a list>";
  if (n.IsMap()) return "<a mapping>";
  return "<null>";
}

// Walks the schema against one YAML mapping, collecting every problem.
class YamlReader {
 public:
  YamlReader(YAML::Node node, std::string path, std::vector<std::string>& problems)
      : node_(std::move(node)), path_(std::move(path)), problems_(problems) {}

  template <class T, class L>
  void value(std::string_view key, T& field, L min_limit, L max_limit, std::string_view unit,
             std::string_view /*doc*/) {
    const T min = static_cast<T>(min_limit);
    const T max = static_cast<T>(max_limit);
    const YAML::Node n = child(key);
    if (!n) return;
    const std::string where = join(path_, key);
    const std::string units = unit.empty() ? "" : " " + std::string(unit);
    if constexpr (std::is_same_v<T, bool>) {
      bool b = false;
      if (!n.IsScalar() || !YAML::convert<bool>::decode(n, b)) {
        problem(where, scalar_text(n), "true or false");
        return;
      }
      field = b;
    } else {
      const std::string allowed = std::string(std::is_integral_v<T> ? "an integer" : "a number") +
                                  " in [" + show(min) + ", " + show(max) + "]" + units;
      T parsed{};
      if (!n.IsScalar() || !YAML::convert<T>::decode(n, parsed)) {
        problem(where, scalar_text(n), allowed);
        return;
      }
      if constexpr (std::is_floating_point_v<T>) {
        if (!std::isfinite(parsed)) {
          problem(where, scalar_text(n), allowed);
          return;
        }
      }
      if (parsed < min || parsed > max) {
        problem(where, scalar_text(n), allowed);
        return;
      }
      field = parsed;
    }
  }

  template <class Enum, std::size_t N>
  void choice(std::string_view key, Enum& field, const core::ChoiceNames<Enum, N>& names,
              std::string_view /*doc*/) {
    const YAML::Node n = child(key);
    if (!n) return;
    std::string allowed = "one of";
    for (const auto& [name, value] : names) {
      if (n.IsScalar() && n.Scalar() == name) {
        field = value;
        return;
      }
      allowed += " '" + std::string(name) + "'";
    }
    problem(join(path_, key), scalar_text(n), allowed);
  }

  void text(std::string_view key, std::string& field, std::string_view /*doc*/) {
    const YAML::Node n = child(key);
    if (!n) return;
    if (!n.IsScalar()) {
      problem(join(path_, key), scalar_text(n), "a string");
      return;
    }
    field = n.Scalar();
  }

  void text_list(std::string_view key, std::vector<std::string>& field, std::string_view /*doc*/) {
    const YAML::Node n = child(key);
    if (!n) return;
    if (!n.IsSequence()) {
      problem(join(path_, key), scalar_text(n), "a list of strings");
      return;
    }
    field.clear();
    for (const auto& item : n) {
      if (!item.IsScalar()) {
        problem(join(path_, key), scalar_text(item), "a list of strings");
        return;
      }
      field.push_back(item.Scalar());
    }
  }

  template <class S>
  void section(std::string_view key, S& sub) {
    const YAML::Node n = child(key);
    if (!n) return;
    const std::string where = join(path_, key);
    if (!n.IsMap()) {
      problem(where, scalar_text(n), "a mapping of keys");
      return;
    }
    YamlReader inner(n, where, problems_);
    sub.visit(inner);
    inner.report_unknown_keys();
  }

  void report_unknown_keys() {
    for (const auto& kv : node_) {
      const auto key = kv.first.as<std::string>();
      if (seen_.count(key) == 0) {
        std::string known;
        for (const auto& k : seen_) known += (known.empty() ? "" : ", ") + k;
        problems_.push_back(join(path_, key) + ": unknown key (known here: " + known + ")");
      }
    }
  }

 private:
  YAML::Node child(std::string_view key) {
    seen_.insert(std::string(key));
    const YAML::Node& root = node_;  // const operator[] never inserts the key
    const YAML::Node n = root[std::string(key)];
    if (!n.IsDefined() || n.IsNull()) return YAML::Node(YAML::NodeType::Undefined);
    return n;
  }
  void problem(const std::string& where, const std::string& found, const std::string& allowed) {
    problems_.push_back(where + ": found '" + found + "', allowed: " + allowed);
  }

  YAML::Node node_;
  std::string path_;
  std::vector<std::string>& problems_;
  std::set<std::string> seen_;
};

// Prints "path.key: value  # unit, doc" for every setting.
class Describer {
 public:
  explicit Describer(std::ostringstream& out, std::string path = "") : out_(out), path_(path) {}

  template <class T, class L>
  void value(std::string_view key, T& field, L, L, std::string_view unit, std::string_view doc) {
    line(key, show(field), unit, doc);
  }
  template <class Enum, std::size_t N>
  void choice(std::string_view key, Enum& field, const core::ChoiceNames<Enum, N>& names,
              std::string_view doc) {
    line(key, std::string(core::choice_name(names, field)), "", doc);
  }
  void text(std::string_view key, std::string& field, std::string_view doc) {
    line(key, "\"" + field + "\"", "", doc);
  }
  void text_list(std::string_view key, std::vector<std::string>& field, std::string_view doc) {
    std::string v = "[";
    for (std::size_t i = 0; i < field.size(); ++i) v += (i ? ", \"" : "\"") + field[i] + "\"";
    line(key, v + "]", "", doc);
  }
  template <class S>
  void section(std::string_view key, S& sub) {
    Describer inner(out_, join(path_, key));
    sub.visit(inner);
  }

 private:
  void line(std::string_view key, const std::string& value, std::string_view unit,
            std::string_view doc) {
    out_ << join(path_, key) << ": " << value << "  # ";
    if (!unit.empty()) out_ << "[" << unit << "] ";
    out_ << doc << "\n";
  }
  std::ostringstream& out_;
  std::string path_;
};

// Lists every key path.
class KeyLister {
 public:
  KeyLister(std::vector<std::string>& keys, std::string path = "") : keys_(keys), path_(path) {}
  template <class T, class L>
  void value(std::string_view key, T&, L, L, std::string_view, std::string_view) {
    keys_.push_back(join(path_, key));
  }
  template <class Enum, std::size_t N>
  void choice(std::string_view key, Enum&, const core::ChoiceNames<Enum, N>&, std::string_view) {
    keys_.push_back(join(path_, key));
  }
  void text(std::string_view key, std::string&, std::string_view) {
    keys_.push_back(join(path_, key));
  }
  void text_list(std::string_view key, std::vector<std::string>&, std::string_view) {
    keys_.push_back(join(path_, key));
  }
  template <class S>
  void section(std::string_view key, S& sub) {
    KeyLister inner(keys_, join(path_, key));
    sub.visit(inner);
  }

 private:
  std::vector<std::string>& keys_;
  std::string path_;
};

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
    problems.push_back("map.size_m: found '" + show(s.map.size_m) + "', allowed: at most 4000 cells " +
                       "a side at map.resolution_m " + show(s.map.resolution_m));
  }
  if (s.lidar.min_range_m >= s.lidar.max_range_m) {
    problems.push_back("lidar.min_range_m: found '" + show(s.lidar.min_range_m) +
                       "', allowed: below lidar.max_range_m (" + show(s.lidar.max_range_m) + ")");
  }
  if (s.risk.turn_slope_min_deg > s.risk.max_slope_deg) {
    problems.push_back("risk.turn_slope_min_deg: found '" + show(s.risk.turn_slope_min_deg) +
                       "', allowed: at most risk.max_slope_deg (" + show(s.risk.max_slope_deg) + ")");
  }
  const double steps = s.planner.horizon_s * s.planner.rate_hz;
  if (std::abs(steps - std::round(steps)) > 1e-6 || steps > 2000) {
    problems.push_back("planner.horizon_s: found '" + show(s.planner.horizon_s) +
                       "', allowed: a whole number of planner periods (1/rate_hz), at most 2000");
  }
}

}  // namespace

ConfigError::ConfigError(std::vector<std::string> problems)
    : std::runtime_error([&] {
        std::string all = "invalid configuration:";
        for (const auto& p : problems) all += "\n  " + p;
        return all;
      }()),
      problems_(std::move(problems)) {}

void apply_presets(Settings& s);  // app/config/presets.cc

Settings default_settings() {
  Settings s;
  apply_presets(s);
  return s;
}

Settings load_settings_text(const std::string& yaml_text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError({origin + ": YAML syntax error: " + e.what()});
  }
  Settings s;
  std::vector<std::string> problems;
  const bool empty = root.IsNull() || !root.IsDefined();
  if (!empty && !root.IsMap()) {
    problems.push_back(origin + ": the top level must be a mapping of sections");
  } else if (!empty) {
    YamlReader reader(root, "", problems);
    s.visit(reader);
    reader.report_unknown_keys();
  }
  if (problems.empty()) {
    // The preset of the file's pipeline first, then the file over it, so an
    // explicit key (planner.cost, ...) wins over the preset.
    Settings preset;
    preset.planner.pipeline = s.planner.pipeline;
    apply_presets(preset);
    if (!empty) {
      YamlReader again(root, "", problems);
      preset.visit(again);
    }
    s = preset;
    cross_check(s, problems);
  }
  if (!problems.empty()) {
    for (auto& p : problems) p = origin + ": " + p;
    throw ConfigError(std::move(problems));
  }
  return s;
}

Settings load_settings_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError({path + ": cannot open the configuration file"});
  std::stringstream text;
  text << in.rdbuf();
  return load_settings_text(text.str(), path);
}

std::vector<std::string> settings_keys() {
  std::vector<std::string> keys;
  KeyLister lister(keys);
  Settings s;
  s.visit(lister);
  return keys;
}

std::string describe_settings(const Settings& settings) {
  std::ostringstream out;
  Describer d(out);
  Settings copy = settings;  // visit() takes non-const references
  copy.visit(d);
  return out.str();
}

}  // namespace ramp::app
