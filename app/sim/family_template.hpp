// The template half of a scenario family (family.hpp): a scenario YAML in
// which a scalar may be a range {min: a, max: b} or a list of choices. This
// file knows what the scenario schema allows at each key, checks a template
// against it, and resolves a template into a concrete scenario mapping with
// a Picker that says which value each key takes. Configuration time only.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace ramp::sim::family {

// What the scenario schema takes at one leaf key.
struct Leaf {
  enum class Kind { kInteger, kNumber, kBool, kChoice, kText, kTextList };
  Kind kind = Kind::kNumber;
  double min = 0.0, max = 0.0;     // kInteger, kNumber: the schema's limits
  std::vector<std::string> names;  // kChoice
  std::string allowed;             // as the loader words it: "a number in [0, 45] deg"
  [[nodiscard]] bool numeric() const noexcept {
    return kind == Kind::kInteger || kind == Kind::kNumber;
  }
};

// Every key of the scenario schema (Scenario::visit), by dotted path.
struct Schema {
  std::map<std::string, Leaf> leaves;
  std::set<std::string> sections;  // "" is the top level
  // "count, shape, ..." under a section, for an unknown key's message.
  [[nodiscard]] std::string known_under(const std::string& section) const;
};
const Schema& scenario_schema();

// A mapping with exactly the keys min and max.
[[nodiscard]] bool is_range(const YAML::Node& n);

// Which value each sampled key takes.
class Picker {
 public:
  virtual ~Picker() = default;
  // An index in [0, n) for the choice list at `path`.
  virtual std::size_t choose(const std::string& path, std::size_t n) = 0;
  // The value's text for the range at `path` (checked by check_template).
  virtual std::string in_range(const std::string& path, const YAML::Node& range,
                               const Leaf& leaf) = 0;
};

// One sampled key met while resolving: a range or a choice list.
struct Met {
  std::string path;
  bool numeric = false;              // a range
  double min = 0.0, max = 0.0;       // numeric
  std::vector<std::string> options;  // a choice: the name of each option
  std::size_t picked = 0;            // a choice: the option taken
  std::string value;                 // the range's value, or the option's name
};

// Problems of a template mapping at `path` ("" for the top level): unknown
// keys, values the schema refuses, malformed ranges and choice lists. A
// `label:` is allowed where label_allowed (a choice option, a variant).
void check_template(const YAML::Node& map, const std::string& path, bool label_allowed,
                    const std::string& origin, std::vector<std::string>& problems);

// The concrete mapping of a checked template: every range and choice list
// replaced by the picker's value, a choice of mappings merged where it stands
// (at a section key: the section; at a leaf key: into the enclosing mapping).
YAML::Node resolve(const YAML::Node& map, const std::string& path, Picker& picker,
                   std::vector<Met>& met);

// Merges `over` into `base`: mappings key by key (ranges are values, not
// mappings), anything else replaced. `over` is copied, never aliased.
void merge_into(YAML::Node& base, const YAML::Node& over);

// The option names of a choice list (a mapping's label, a leaf key's value
// in the option, the scalar itself, or "#i").
std::vector<std::string> option_names(const YAML::Node& list, const std::string& key);

// `map` without its label key (a copy).
YAML::Node without_label(const YAML::Node& map);

// A sampled number as the YAML text written for it: six significant digits,
// kept inside [min, max] against rounding.
std::string number_text(double v, const YAML::Node& range);

}  // namespace ramp::sim::family
