// ramp-sim run / check-scenario: one trial, printed and optionally written;
// run --family samples the trial's scenario from the seed.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "app/sim/commands.hpp"
#include "app/sim/experiment.hpp"
#include "app/sim/pipeline.hpp"
#include "app/sim/scenario.hpp"
#include "app/sim/sil.hpp"
#include "app/sim/trial_source.hpp"

namespace ramp::sim {

int check_scenario_command(const Options& o) {
  std::fputs(describe_scenario(load_scenario_file(o.scenario)).c_str(), stdout);
  return 0;
}

int run_command(const Options& o) {
  const TrialSetup t = TrialSource(o.scenario, o.family).at(o.seed);
  if (!o.write_scenario.empty()) {
    // Written before the trial, so a trial that never ends still leaves it.
    std::ofstream f(o.write_scenario);
    f << scenario_file_text(t);
    if (!f) throw std::runtime_error("cannot write " + o.write_scenario);
  }
  const app::Settings robot = load_robot(o, t.scenario);
  const std::string label = o.pipelines.empty() ? "ramp" : o.pipelines.front();
  const double scale = o.alpha_scale > 0 ? o.alpha_scale : default_alpha_scale(robot);
  const TrialResult r =
      run_trial(t.scenario, pipeline_settings(robot, label, scale), o.seed, label, repo_root());
  std::printf("%s\n", trial_line(r).c_str());
  std::printf("%s: %s\n", t.feasibility.feasible ? "feasible" : "infeasible",
              t.feasibility.reason.c_str());
  if (!o.out.empty()) {
    std::filesystem::create_directories(o.out);
    std::vector<std::string> factor_names;
    for (const auto& [name, value] : t.factors) factor_names.push_back(name);
    write_trials_csv(o.out + "/trials.csv", {r}, {&t}, factor_names);
    write_trace_csv(o.out + "/trace.csv", r);
  }
  return 0;
}

}  // namespace ramp::sim
