#include "app/sim/trial_source.hpp"

#include "app/sim/experiment.hpp"
#include "app/sim/world.hpp"

namespace ramp::sim {

TrialSource::TrialSource(const std::string& scenario_file, const std::string& family_file) {
  if (!family_file.empty()) {
    family_ = load_family_file(family_file);
  } else {
    scenario_ = load_scenario_file(scenario_file);
  }
}

TrialSetup TrialSource::at(std::uint64_t seed) const {
  TrialSetup t;
  double margin = kDefaultFeasibilityMargin;
  if (family_) {
    SampledScenario s = sample_family(*family_, seed);
    t.scenario = std::move(s.scenario);
    t.factors = std::move(s.factors);
    t.yaml = std::move(s.yaml);
    margin = family_->feasibility_margin;
  } else {
    t.scenario = scenario_;
  }
  t.feasibility = judge_feasibility(t.scenario, build_world(t.scenario, seed, repo_root()), margin);
  return t;
}

const std::string& TrialSource::name() const noexcept {
  return family_ ? family_->name : scenario_.name;
}

std::vector<FamilyDimension> TrialSource::dimensions() const {
  return family_ ? family_->dimensions : std::vector<FamilyDimension>{};
}

std::string scenario_file_text(const TrialSetup& t) {
  return t.yaml + "# feasibility: " + (t.feasibility.feasible ? "feasible, " : "infeasible, ") +
         t.feasibility.reason + "\n";
}

}  // namespace ramp::sim
