// The experiment: trials of every pipeline on the same seeds, side by side
// on the cores, written as trials.csv (one row a trial), per-trial traces,
// summary.md (the paper's table with 95% confidence intervals) and the
// figures. --shard i/n runs every n-th trial; `merge` joins the parts. With
// --family, trial i samples its scenario from seed S + i and every pipeline
// runs that same scenario; trials.csv gets a column per sampled dimension
// and factors.md / factors.csv the rates by factor.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "app/config/settings.hpp"
#include "app/sim/scenario.hpp"
#include "app/sim/sil.hpp"
#include "app/sim/trial_source.hpp"

namespace ramp::sim {

struct Options {
  std::string scenario, config, out;
  std::string family;          // --family F (or sample-family F): sampled scenarios
  std::string write_scenario;  // run --family: the sampled scenario's file
  std::vector<std::string> pipelines;
  int trials = 50;
  std::uint64_t seed = 1;
  int jobs = 0;  // 0: every core
  int shard_index = 0, shard_count = 1;
  double alpha_scale = 0.0;  // 0: default_alpha_scale()
  bool figures = true;
  std::vector<std::string> parts;  // merge: the part directories
};

Options parse_options(const std::vector<std::string>& args);
// The repository root (figures script, robot configs named in scenarios).
std::string repo_root();
app::Settings load_robot(const Options& o, const Scenario& s);

std::string trial_line(const TrialResult& r);
// setups: one a row (feasibility, a family's factors), or empty (HIL: the
// feasibility cells left empty); factor_names: the family's dimensions.
void write_trials_csv(const std::string& path, const std::vector<TrialResult>& rows,
                      const std::vector<const TrialSetup*>& setups = {},
                      const std::vector<std::string>& factor_names = {});
void write_trace_csv(const std::string& path, const TrialResult& r);

int run_experiment(const Options& o);
// ramp-sim sample-family F --seed N [--out FILE].
int sample_family_command(const Options& o);
int merge_parts(const Options& o);

}  // namespace ramp::sim
