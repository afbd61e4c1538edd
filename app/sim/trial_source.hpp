// Where a trial's scenario comes from: one scenario file for every seed
// (--scenario), or a family sampled from the trial seed (--family). Either
// way the trial is judged feasible or not (feasibility.hpp), and a family's
// trial carries the value of every sampled dimension for trials.csv.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "app/sim/family.hpp"
#include "app/sim/feasibility.hpp"
#include "app/sim/scenario.hpp"

namespace ramp::sim {

struct TrialSetup {
  Scenario scenario;
  Feasibility feasibility;
  std::vector<std::pair<std::string, std::string>> factors;  // a family's dimensions
  std::string yaml;  // a family's sample as a scenario file; empty for --scenario
};

class TrialSource {
 public:
  // Configuration time: loads and checks the file (app::ConfigError).
  TrialSource(const std::string& scenario_file, const std::string& family_file);
  // The trial with this seed: the family sampled from it, the feasibility
  // judged on the world the seed builds.
  [[nodiscard]] TrialSetup at(std::uint64_t seed) const;
  // The scenario's or the family's name (the summary's title).
  [[nodiscard]] const std::string& name() const noexcept;
  // Empty for --scenario.
  [[nodiscard]] std::vector<FamilyDimension> dimensions() const;

 private:
  std::optional<Family> family_;
  Scenario scenario_;
};

// The sampled scenario as a file: the family's YAML and its feasibility as a
// comment (`ramp-sim run --scenario` of it repeats the trial).
std::string scenario_file_text(const TrialSetup& t);

}  // namespace ramp::sim
