#include "app/sim/family.hpp"

#include <algorithm>
#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "app/config/schema_yaml.hpp"
#include "app/config/settings.hpp"
#include "app/sim/family_template.hpp"
#include "app/sim/world.hpp"

namespace ramp::sim {
namespace {

using family::Leaf;
using family::Met;
using family::Picker;

// Load-time instantiations at most (each a scenario load, ~0.1 ms): a family
// is a few dozen keys; beyond this it is a generated file gone wrong.
constexpr std::size_t kMaxChecks = 1000;
constexpr double kMinMargin = 0.05, kMaxMargin = 1.0;

// FNV-1a: a key path's stream, the same on every standard library.
std::uint64_t path_hash(const std::string& s) noexcept {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const unsigned char c : s) h = (h ^ c) * 0x100000001b3ull;
  return h;
}

// Trials: each key draws from its own stream, seeded by the trial seed and
// the key's path.
class RandomPicker final : public Picker {
 public:
  explicit RandomPicker(std::uint64_t seed) noexcept : seed_mix_(SplitMix64(seed).next()) {}
  std::size_t choose(const std::string& path, std::size_t n) override {
    return static_cast<std::size_t>(stream(path).next() % n);
  }
  std::string in_range(const std::string& path, const YAML::Node& range,
                       const Leaf& leaf) override {
    SplitMix64 r = stream(path);
    if (leaf.kind == Leaf::Kind::kInteger) {
      const auto lo = range["min"].as<long long>(), hi = range["max"].as<long long>();
      const auto span = static_cast<std::uint64_t>(hi - lo) + 1;
      return std::to_string(lo + static_cast<long long>(r.next() % span));
    }
    return family::number_text(r.uniform(range["min"].as<double>(), range["max"].as<double>()),
                               range);
  }

 private:
  [[nodiscard]] SplitMix64 stream(const std::string& path) const noexcept {
    return SplitMix64(seed_mix_ ^ path_hash(path));
  }
  std::uint64_t seed_mix_;
};

// Load-time checks: the keys in `fixed` at an end of their range (0: min,
// 1: max) or at a given option; every other range at its midpoint, every
// other choice at its first option.
class FixedPicker final : public Picker {
 public:
  explicit FixedPicker(const std::map<std::string, std::size_t>& fixed) : fixed_(fixed) {}
  std::size_t choose(const std::string& path, std::size_t n) override {
    const auto it = fixed_.find(path);
    return it == fixed_.end() ? 0 : std::min(it->second, n - 1);
  }
  std::string in_range(const std::string& path, const YAML::Node& range,
                       const Leaf& leaf) override {
    const auto it = fixed_.find(path);
    if (it != fixed_.end()) return range[it->second == 0 ? "min" : "max"].Scalar();
    if (leaf.kind == Leaf::Kind::kInteger) {
      const auto lo = range["min"].as<long long>(), hi = range["max"].as<long long>();
      return std::to_string(lo + (hi - lo) / 2);
    }
    return family::number_text((range["min"].as<double>() + range["max"].as<double>()) / 2, range);
  }

 private:
  const std::map<std::string, std::size_t>& fixed_;
};

// The variants taken, merged over the root, then every range and choice resolved.
YAML::Node instantiate(const Family& f, Picker& picker, std::vector<Met>& met) {
  YAML::Node merged = YAML::Clone(f.root);
  for (const auto& g : f.variants) {
    Met m;
    m.path = "variants." + g.name;
    m.options = g.labels;
    m.picked = picker.choose(m.path, g.entries.size());
    m.value = g.labels[m.picked];
    family::merge_into(merged, g.entries[m.picked]);
    met.push_back(std::move(m));
  }
  return family::resolve(merged, "", picker, met);
}

std::string emit(const YAML::Node& n) {
  YAML::Emitter out;
  out << n;
  return std::string(out.c_str()) + "\n";
}

void read_variants(const YAML::Node& v, Family& f, std::vector<std::string>& problems) {
  using app::schema::scalar_text;
  using app::schema::where_in_file;
  const auto bad = [&](const std::string& path, const YAML::Node& n, const std::string& allowed) {
    problems.push_back(f.origin + ": " + path + ": found '" + scalar_text(n) +
                       "', allowed: " + allowed + where_in_file(n));
  };
  if (!v.IsMap()) {
    bad("variants", v, "a mapping of named groups, each a list of partial scenarios");
    return;
  }
  std::set<std::string> names;
  for (const auto& kv : v) {
    const std::string name = kv.first.IsScalar() ? kv.first.Scalar() : "";
    const std::string path = "variants." + name;
    if (name.empty() || name.find_first_of(".,# ") != std::string::npos ||
        !names.insert(name).second) {
      bad("variants", kv.first, "unique group names without '.', ',', '#' or spaces");
      continue;
    }
    if (!kv.second.IsSequence() || kv.second.size() == 0) {
      bad(path, kv.second, "a non-empty list of partial scenarios");
      continue;
    }
    VariantGroup g;
    g.name = name;
    g.labels = family::option_names(kv.second, "");
    for (const auto& entry : kv.second) {
      if (!entry.IsMap()) {
        bad(path, entry, "a partial scenario (a mapping, with an optional label)");
        continue;
      }
      family::check_template(entry, "", true, f.origin, problems);
      g.entries.push_back(family::without_label(entry));
    }
    f.variants.push_back(std::move(g));
  }
}

void read_margin(const YAML::Node& v, Family& f, std::vector<std::string>& problems) {
  double m = 0.0;
  if (!v.IsScalar() || !YAML::convert<double>::decode(v, m) || !(m >= kMinMargin) ||
      !(m <= kMaxMargin)) {
    problems.push_back(f.origin + ": feasibility_margin: found '" + app::schema::scalar_text(v) +
                       "', allowed: a number in [" + app::schema::show(kMinMargin) + ", " +
                       app::schema::show(kMaxMargin) + "] (tan(slope) < margin * friction)" +
                       app::schema::where_in_file(v));
    return;
  }
  f.feasibility_margin = m;
}

// Splits the family keys off the scenario template and checks the template.
void read_family(const YAML::Node& root, Family& f, std::vector<std::string>& problems) {
  f.root = YAML::Node(YAML::NodeType::Map);
  for (const auto& kv : root) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "";
    if (key == "variants") {
      read_variants(kv.second, f, problems);
    } else if (key == "feasibility_margin") {
      read_margin(kv.second, f, problems);
    } else {
      f.root.force_insert(kv.first, kv.second);  // duplicates kept: the check names them
    }
  }
  family::check_template(f.root, "", false, f.origin, problems);
  const YAML::Node& tmpl = f.root;  // const operator[] never inserts
  const YAML::Node name = tmpl["name"];
  if (name && !name.IsScalar()) {
    problems.push_back(f.origin + ": name: found '" + app::schema::scalar_text(name) +
                       "', allowed: a string (the family's name)" +
                       app::schema::where_in_file(name));
  }
  f.name =
      name && name.IsScalar() ? name.Scalar() : std::filesystem::path(f.origin).stem().string();
}

void record(const std::vector<Met>& met, Family& f) {
  for (const auto& m : met) {
    auto it = std::find_if(f.dimensions.begin(), f.dimensions.end(),
                           [&](const FamilyDimension& d) { return d.name == m.path; });
    if (it == f.dimensions.end()) {
      FamilyDimension d;
      d.name = m.path;
      d.numeric = m.numeric;
      d.min = m.min;
      d.max = m.max;
      if (!m.numeric) d.choices = m.options;
      f.dimensions.push_back(std::move(d));
      continue;
    }
    if (it->numeric && m.numeric) {
      it->min = std::min(it->min, m.min);
      it->max = std::max(it->max, m.max);
    } else if (!it->numeric) {
      for (const auto& o : m.options) {
        if (std::find(it->choices.begin(), it->choices.end(), o) == it->choices.end())
          it->choices.push_back(o);
      }
    }
  }
}

// The instantiation the problems came from, for the message.
std::string where_sampled(const std::map<std::string, std::size_t>& fixed,
                          const std::vector<Met>& met) {
  std::string out;
  for (const auto& [fixed_path, which] : fixed) {
    const std::string& path = fixed_path;  // a lambda cannot capture a structured binding
    const auto m =
        std::find_if(met.begin(), met.end(), [&](const Met& x) { return x.path == path; });
    if (m == met.end()) continue;
    out += out.empty() ? "with " : " and ";
    out += m->numeric ? path + " at its " + (which == 0 ? "min" : "max") + " (" + m->value + ")"
                      : path + " = " + m->value;
  }
  return out.empty() ? "with every range at its midpoint and every first choice" : out;
}

// Both ends of every range and every option of every choice, one at a time,
// in each variant: the family instantiated there must load as a scenario.
class EndChecks {
 public:
  EndChecks(Family& f, std::vector<std::string>& problems) : f_(f), problems_(problems) {}

  void run() {
    std::vector<std::map<std::string, std::size_t>> contexts{{}};
    for (const auto& g : f_.variants) {
      for (std::size_t e = 1; e < g.entries.size(); ++e)
        contexts.push_back({{"variants." + g.name, e}});
    }
    for (const auto& c : contexts) {
      std::set<std::string> seen;
      explore(c, seen);
    }
  }

 private:
  void explore(const std::map<std::string, std::size_t>& fixed, std::set<std::string>& seen) {
    if (++checks_ > kMaxChecks) {
      if (checks_ == kMaxChecks + 1) {
        problems_.push_back(f_.origin + ": the family needs more than " +
                            std::to_string(kMaxChecks) +
                            " instantiations to check, allowed: fewer ranges, choices and "
                            "variants (split it into several families)");
      }
      return;
    }
    FixedPicker picker(fixed);
    std::vector<Met> met;
    try {
      const YAML::Node concrete = instantiate(f_, picker, met);
      (void)load_scenario_text(emit(concrete), "sample");
    } catch (const app::ConfigError& e) {
      report(e, where_sampled(fixed, met));
    }
    record(met, f_);
    for (const auto& m : met) {
      if (fixed.count(m.path) != 0 || m.path.rfind("variants.", 0) == 0) continue;
      if (!seen.insert(m.path).second) continue;
      const std::size_t n = m.numeric ? 2 : m.options.size();
      for (std::size_t e = 0; e < n; ++e) {
        if (!m.numeric && e == m.picked) continue;  // this instantiation took it
        auto more = fixed;
        more[m.path] = e;
        explore(more, seen);
      }
    }
  }

  // The loader's problems, without their place in the generated text.
  void report(const app::ConfigError& e, const std::string& where) {
    static const std::regex place(R"( \(line \d+, column \d+\))");
    for (const auto& p : e.problems()) {
      std::string inner = std::regex_replace(p, place, "");
      if (inner.rfind("sample: ", 0) == 0) inner = inner.substr(8);
      if (reported_.insert(inner).second) {
        problems_.push_back(f_.origin + ": " + where + ": " + inner);
      }
    }
  }

  Family& f_;
  std::vector<std::string>& problems_;
  std::set<std::string> reported_;
  std::size_t checks_ = 0;
};

// A leaf's text in the concrete mapping ("" when the key is not written).
std::string leaf_text(const YAML::Node& concrete, const std::string& path) {
  YAML::Node n = concrete;  // a handle: reset() moves it, operator= would overwrite
  std::stringstream parts(path);
  for (std::string key; std::getline(parts, key, '.');) {
    if (!n.IsMap()) return "";
    const YAML::Node& at = n;  // const operator[] never inserts
    const YAML::Node child = at[key];
    if (!child) return "";
    n.reset(child);
  }
  return n.IsScalar() ? n.Scalar() : "";
}

std::string one_line(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  return s;
}

[[noreturn]] void fail(std::vector<std::string> problems) {
  app::schema::cap_problems(problems);
  throw app::ConfigError(std::move(problems));
}

}  // namespace

Family load_family_text(const std::string& yaml_text, const std::string& origin) {
  std::vector<std::string> problems;
  Family f;
  f.origin = origin;
  try {
    const YAML::Node root = app::schema::parse_document(yaml_text, problems);
    if (problems.empty() && !root.IsMap()) {
      problems.push_back(origin +
                         ": the top level must be a mapping (a scenario with ranges, "
                         "choices and variants), found " +
                         app::schema::scalar_text(root));
    }
    if (problems.empty()) read_family(root, f, problems);
    if (problems.empty()) EndChecks(f, problems).run();
  } catch (const YAML::Exception& e) {
    problems.push_back(origin + ": unreadable YAML: " + e.msg);
  }
  if (!problems.empty()) {
    for (auto& p : problems) {
      if (p.rfind(origin + ": ", 0) != 0) p = origin + ": " + p;
    }
    fail(std::move(problems));
  }
  return f;
}

Family load_family_file(const std::string& path) {
  return load_family_text(
      app::read_config_file(path, "family", "a scenario family (see config/scenarios/families/)"),
      path);
}

SampledScenario sample_family(const Family& f, std::uint64_t seed) {
  RandomPicker picker(seed);
  std::vector<Met> met;
  const YAML::Node resolved = instantiate(f, picker, met);
  YAML::Node concrete(YAML::NodeType::Map);
  concrete["name"] = f.name + "#" + std::to_string(seed);
  for (const auto& kv : resolved) {
    if (kv.first.Scalar() != "name") concrete[kv.first.Scalar()] = kv.second;
  }
  SampledScenario out;
  for (const auto& d : f.dimensions) {
    const auto m =
        std::find_if(met.begin(), met.end(), [&](const Met& x) { return x.path == d.name; });
    out.factors.emplace_back(d.name,
                             one_line(m != met.end() ? m->value : leaf_text(concrete, d.name)));
  }
  std::ostringstream head;
  head << "# " << f.name << " seed " << seed << ", sampled from " << f.origin
       << " (ramp-sim sample-family); `ramp-sim run --scenario` this file with --seed " << seed
       << " repeats the trial.\n";
  for (const auto& [name, value] : out.factors) head << "#   " << name << ": " << value << "\n";
  out.yaml = head.str() + emit(concrete);
  out.scenario = load_scenario_text(out.yaml, f.origin + " seed " + std::to_string(seed));
  return out;
}

}  // namespace ramp::sim
