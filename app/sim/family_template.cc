#include "app/sim/family_template.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <type_traits>

#include "app/config/schema_yaml.hpp"
#include "app/sim/scenario.hpp"

namespace ramp::sim::family {
namespace {

using app::schema::join;
using app::schema::scalar_text;
using app::schema::show;
using app::schema::where_in_file;
using Kind = Leaf::Kind;

// Walks Scenario::visit once and records what every key takes, worded as
// app::schema::YamlReader words it, so a family's messages read like a
// scenario's.
class SchemaLister {
 public:
  SchemaLister(Schema& s, std::string path) : s_(s), path_(std::move(path)) {
    s_.sections.insert(path_);
  }
  template <class T, class L>
  void value(std::string_view key, T&, L lo, L hi, std::string_view unit, std::string_view) {
    Leaf leaf;
    if constexpr (std::is_same_v<T, bool>) {
      leaf.kind = Kind::kBool;
      leaf.allowed = "true or false";
    } else {
      leaf.kind = std::is_integral_v<T> ? Kind::kInteger : Kind::kNumber;
      leaf.min = static_cast<double>(static_cast<T>(lo));
      leaf.max = static_cast<double>(static_cast<T>(hi));
      leaf.allowed = std::string(std::is_integral_v<T> ? "an integer" : "a number") + " in [" +
                     show(static_cast<T>(lo)) + ", " + show(static_cast<T>(hi)) + "]" +
                     (unit.empty() ? "" : " " + std::string(unit));
    }
    s_.leaves[join(path_, key)] = leaf;
  }
  template <class Enum, std::size_t N>
  void choice(std::string_view key, Enum&, const core::ChoiceNames<Enum, N>& names,
              std::string_view) {
    Leaf leaf;
    leaf.kind = Kind::kChoice;
    leaf.allowed = "one of";
    for (const auto& [name, value] : names) {
      leaf.names.emplace_back(name);
      leaf.allowed += " '" + std::string(name) + "'";
    }
    s_.leaves[join(path_, key)] = leaf;
  }
  void text(std::string_view key, std::string&, std::string_view) {
    s_.leaves[join(path_, key)] = Leaf{Kind::kText, 0, 0, {}, "a string"};
  }
  void text_list(std::string_view key, std::vector<std::string>&, std::string_view) {
    s_.leaves[join(path_, key)] = Leaf{Kind::kTextList, 0, 0, {}, "a list of strings"};
  }
  template <class S>
  void section(std::string_view key, S& sub) {
    SchemaLister inner(s_, join(path_, key));
    sub.visit(inner);
  }

 private:
  Schema& s_;
  std::string path_;
};

void problem(std::vector<std::string>& out, const std::string& origin, const std::string& path,
             const std::string& found, const std::string& allowed, const YAML::Node& at) {
  out.push_back(origin + ": " + path + ": found '" + found + "', allowed: " + allowed +
                where_in_file(at));
}

// A sequence at a text_list key is its value; a list of lists is a choice.
bool is_choice(const YAML::Node& v, const Leaf& leaf) {
  if (!v.IsSequence()) return false;
  if (leaf.kind != Kind::kTextList) return true;
  return v.size() > 0 && !v[0].IsScalar();
}

// A scalar as the scenario loader would take it at this key.
bool scalar_ok(const YAML::Node& n, const Leaf& leaf) {
  if (!n.IsScalar()) return false;
  switch (leaf.kind) {
    case Kind::kBool: {
      bool b = false;
      return YAML::convert<bool>::decode(n, b);
    }
    case Kind::kInteger: {
      long long i = 0;
      return YAML::convert<long long>::decode(n, i) && static_cast<double>(i) >= leaf.min &&
             static_cast<double>(i) <= leaf.max;
    }
    case Kind::kNumber: {
      double d = 0.0;
      return YAML::convert<double>::decode(n, d) && std::isfinite(d) && d >= leaf.min &&
             d <= leaf.max;
    }
    case Kind::kChoice:
      for (const auto& name : leaf.names) {
        if (n.Scalar() == name) return true;
      }
      return false;
    case Kind::kText:
      return true;
    case Kind::kTextList:
      return false;
  }
  return false;
}

void check_scalar(const YAML::Node& n, const std::string& path, const Leaf& leaf,
                  const std::string& origin, std::vector<std::string>& problems) {
  if (!scalar_ok(n, leaf)) problem(problems, origin, path, scalar_text(n), leaf.allowed, n);
}

void check_text_list(const YAML::Node& n, const std::string& path, const std::string& origin,
                     std::vector<std::string>& problems) {
  for (const auto& item : n) {
    if (!item.IsScalar())
      problem(problems, origin, path, scalar_text(item), "a list of strings", item);
  }
}

std::string range_text(const YAML::Node& r) {
  return "{min: " + scalar_text(r["min"]) + ", max: " + scalar_text(r["max"]) + "}";
}

void check_range(const YAML::Node& r, const std::string& path, const Leaf& leaf,
                 const std::string& origin, std::vector<std::string>& problems) {
  if (!leaf.numeric()) {
    problem(problems, origin, path, range_text(r),
            leaf.allowed + " (a range {min, max} takes a number key; give a list of choices)", r);
    return;
  }
  const std::size_t before = problems.size();
  double ends[2] = {0.0, 0.0};
  const char* names[2] = {"min", "max"};
  for (int i = 0; i < 2; ++i) {
    const YAML::Node n = r[names[i]];
    if (!scalar_ok(n, leaf)) {
      problem(problems, origin, path + "." + names[i], scalar_text(n), leaf.allowed, n);
      continue;
    }
    ends[i] = YAML::convert<double>::decode(n, ends[i]) ? ends[i] : 0.0;
  }
  if (problems.size() == before && ends[0] > ends[1]) {
    problem(problems, origin, path, range_text(r), "a range with min <= max", r);
  }
}

void check_section(const YAML::Node& v, const std::string& path, const std::string& origin,
                   std::vector<std::string>& problems) {
  if (v.IsNull()) return;  // the section's defaults
  if (v.IsMap()) {
    check_template(v, path, false, origin, problems);
    return;
  }
  if (v.IsSequence() && v.size() > 0) {
    for (const auto& option : v) {
      if (option.IsMap()) {
        check_template(option, path, true, origin, problems);
      } else {
        problem(problems, origin, path, scalar_text(option), "a mapping (an option of the list)",
                option);
      }
    }
    return;
  }
  problem(problems, origin, path, scalar_text(v),
          "a mapping of keys, or a non-empty list of mappings to choose from", v);
}

void check_leaf(const YAML::Node& v, const std::string& path, const std::string& parent,
                const Leaf& leaf, const std::string& origin, std::vector<std::string>& problems) {
  if (v.IsNull()) return;  // the key's default
  if (is_range(v)) {
    check_range(v, path, leaf, origin, problems);
  } else if (v.IsMap()) {
    const bool half_range = v["min"] || v["max"];
    problem(problems, origin, path, scalar_text(v),
            half_range ? "a range {min: A, max: B} (both ends, no other key)"
                       : leaf.allowed + ", a range {min: A, max: B} or a list of choices",
            v);
  } else if (is_choice(v, leaf)) {
    if (v.size() == 0) problem(problems, origin, path, "[]", "a non-empty list of choices", v);
    for (const auto& option : v) {
      if (option.IsMap()) {
        check_template(option, parent, true, origin, problems);  // merged where the key stands
      } else if (option.IsSequence() && leaf.kind == Kind::kTextList) {
        check_text_list(option, path, origin, problems);
      } else if (option.IsScalar()) {
        check_scalar(option, path, leaf, origin, problems);
      } else {
        problem(problems, origin, path, scalar_text(option), leaf.allowed + " (a choice)", option);
      }
    }
  } else if (v.IsSequence()) {
    check_text_list(v, path, origin, problems);
  } else {
    check_scalar(v, path, leaf, origin, problems);
  }
}

std::size_t pick(const std::string& path, const std::string& key, const YAML::Node& list,
                 Picker& picker, std::vector<Met>& met) {
  Met m;
  m.path = path;
  m.options = option_names(list, key);
  m.picked = picker.choose(path, list.size());
  m.value = m.options[m.picked];
  met.push_back(std::move(m));
  return met.back().picked;
}

}  // namespace

const Schema& scenario_schema() {
  static const Schema schema = [] {
    Schema s;
    SchemaLister lister(s, "");
    Scenario sc;
    sc.visit(lister);
    return s;
  }();
  return schema;
}

std::string Schema::known_under(const std::string& section) const {
  std::string out;
  const std::string prefix = section.empty() ? "" : section + ".";
  const auto add = [&](const std::string& p) {
    if (p.size() <= prefix.size() || p.compare(0, prefix.size(), prefix) != 0) return;
    const std::string rest = p.substr(prefix.size());
    if (rest.find('.') == std::string::npos) out += (out.empty() ? "" : ", ") + rest;
  };
  for (const auto& [p, leaf] : leaves) add(p);
  for (const auto& p : sections) add(p);
  return out;
}

bool is_range(const YAML::Node& n) { return n.IsMap() && n.size() == 2 && n["min"] && n["max"]; }

void check_template(const YAML::Node& map, const std::string& path, bool label_allowed,
                    const std::string& origin, std::vector<std::string>& problems) {
  const Schema& schema = scenario_schema();
  std::set<std::string> given;
  for (const auto& kv : map) {
    if (!kv.first.IsScalar()) {
      problem(problems, origin, path.empty() ? "top level" : path, "a key " + scalar_text(kv.first),
              "plain key names", kv.first);
      continue;
    }
    const std::string key = kv.first.Scalar();
    const std::string p = join(path, key);
    if (!given.insert(key).second) {
      problems.push_back(origin + ": " + p + where_in_file(kv.first) +
                         ": key given more than once, allowed: each key once");
      continue;
    }
    if (key == "label" && label_allowed) {
      if (!kv.second.IsScalar())
        problem(problems, origin, p, scalar_text(kv.second), "a name", kv.second);
      continue;
    }
    if (schema.sections.count(p) != 0) {
      check_section(kv.second, p, origin, problems);
      continue;
    }
    const auto leaf = schema.leaves.find(p);
    if (leaf == schema.leaves.end()) {
      problems.push_back(origin + ": " + p + ": unknown key" + where_in_file(kv.first) +
                         " (known here: " + schema.known_under(path) +
                         (label_allowed ? ", label" : "") + ")");
      continue;
    }
    check_leaf(kv.second, p, path, leaf->second, origin, problems);
  }
}

YAML::Node resolve(const YAML::Node& map, const std::string& path, Picker& picker,
                   std::vector<Met>& met) {
  const Schema& schema = scenario_schema();
  YAML::Node out(YAML::NodeType::Map);
  std::vector<YAML::Node> merges;  // options of leaf-key choices, merged over their siblings
  for (const auto& kv : map) {
    const std::string key = kv.first.Scalar();
    const std::string p = join(path, key);
    const YAML::Node v = kv.second;
    if (key == "label" && schema.leaves.count(p) == 0) continue;
    if (schema.sections.count(p) != 0) {
      if (v.IsSequence()) {
        out[key] = resolve(v[pick(p, key, v, picker, met)], p, picker, met);
      } else {
        out[key] = v.IsMap() ? resolve(v, p, picker, met) : YAML::Clone(v);
      }
      continue;
    }
    const Leaf& leaf = schema.leaves.at(p);  // check_template refused unknown keys
    if (is_range(v)) {
      Met m;
      m.path = p;
      m.numeric = true;
      m.min = v["min"].as<double>();
      m.max = v["max"].as<double>();
      m.value = picker.in_range(p, v, leaf);
      out[key] = m.value;
      met.push_back(std::move(m));
    } else if (is_choice(v, leaf)) {
      const YAML::Node option = v[pick(p, key, v, picker, met)];
      if (option.IsMap()) {
        merges.push_back(resolve(option, path, picker, met));
      } else {
        out[key] = YAML::Clone(option);
      }
    } else {
      out[key] = YAML::Clone(v);
    }
  }
  for (const auto& m : merges) merge_into(out, m);
  return out;
}

void merge_into(YAML::Node& base, const YAML::Node& over) {
  for (const auto& kv : over) {
    const std::string key = kv.first.Scalar();
    const YAML::Node& const_base = base;  // const operator[] never inserts
    const YAML::Node existing = const_base[key];
    if (existing && existing.IsMap() && !is_range(existing) && kv.second.IsMap() &&
        !is_range(kv.second)) {
      YAML::Node child = base[key];
      merge_into(child, kv.second);
    } else {
      base[key] = YAML::Clone(kv.second);
    }
  }
}

std::vector<std::string> option_names(const YAML::Node& list, const std::string& key) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node o = list[i];
    std::string name = "#" + std::to_string(i);
    if (o.IsScalar()) {
      name = o.Scalar();
    } else if (o.IsMap() && o["label"] && o["label"].IsScalar()) {
      name = o["label"].Scalar();
    } else if (o.IsMap() && o[key] && o[key].IsScalar()) {
      name = o[key].Scalar();
    }
    names.push_back(name);
  }
  return names;
}

YAML::Node without_label(const YAML::Node& map) {
  YAML::Node out(YAML::NodeType::Map);
  for (const auto& kv : map) {
    if (kv.first.Scalar() != "label") out[kv.first.Scalar()] = YAML::Clone(kv.second);
  }
  return out;
}

std::string number_text(double v, const YAML::Node& range) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  const double back = std::strtod(b, nullptr);
  if (back < range["min"].as<double>()) return range["min"].Scalar();
  if (back > range["max"].as<double>()) return range["max"].Scalar();
  return b;
}

}  // namespace ramp::sim::family
