// Scenario families (config/scenarios/families/*.yaml): a scenario YAML in
// which any scalar may be a range {min: a, max: b} (uniform; integer keys take
// whole numbers) or a list of choices (one taken uniformly; a mapping option
// is merged where the key stands, so one choice can switch several keys), plus
//
//   variants:                 # named groups, one entry of each taken per trial
//     platform:
//       - {label: warthog, platform: warthog, robot_config: config/sim.yaml}
//       - {label: husky, platform: husky, robot_config: config/husky.yaml}
//   feasibility_margin: 0.8   # feasibility.hpp: tan(slope) < margin * friction
//
// A variant entry is a partial scenario (itself holding ranges and choices)
// merged over the rest, in the order the groups are written. The trial seed
// alone decides a sample: each key draws from its own stream (the seed and a
// hash of the key's path), so adding a key to a family leaves the others'
// values as they were. Configuration time only: loading checks every key,
// every choice and both ends of every range (the family instantiated there),
// and throws app::ConfigError naming the key, the value and what is allowed.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "app/sim/scenario.hpp"

namespace ramp::sim {

// One sampled dimension of a family: a column of trials.csv ("f_" + name).
struct FamilyDimension {
  std::string name;  // dotted key path, or "variants.<group>"
  bool numeric = false;
  double min = 0.0, max = 0.0;       // numeric: the family's range (all variants)
  std::vector<std::string> choices;  // otherwise: the option names, in the file's order
};

struct VariantGroup {
  std::string name;
  std::vector<YAML::Node> entries;  // labels removed
  std::vector<std::string> labels;  // label, or "#i"
};

struct Family {
  std::string name, origin;
  YAML::Node root;  // the scenario template, family keys removed
  std::vector<VariantGroup> variants;
  double feasibility_margin = 0.8;
  std::vector<FamilyDimension> dimensions;  // every sampled key, in the file's order
};

struct SampledScenario {
  Scenario scenario;  // name: "<family>#<seed>"
  std::string yaml;   // a plain scenario file that loads to `scenario`
  std::vector<std::pair<std::string, std::string>> factors;  // (dimension name, value)
};

Family load_family_text(const std::string& yaml_text, const std::string& origin);
Family load_family_file(const std::string& path);

// The trial's scenario; throws app::ConfigError if this sample breaks a
// cross-check of the scenario loader that the end checks did not meet.
SampledScenario sample_family(const Family& f, std::uint64_t seed);

// trials.csv column of a dimension.
inline std::string factor_column(const std::string& dimension) { return "f_" + dimension; }

}  // namespace ramp::sim
