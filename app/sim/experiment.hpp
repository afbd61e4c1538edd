// The experiment: trials of every pipeline on the same seeds, side by side
// on the cores, written as trials.csv (one row a trial), per-trial traces,
// summary.md (the paper's table with 95% confidence intervals) and the
// figures. --shard i/n runs every n-th trial; `merge` joins the parts.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "app/config/settings.hpp"
#include "app/sim/scenario.hpp"
#include "app/sim/sil.hpp"

namespace ramp::sim {

struct Options {
  std::string scenario, config, out;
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
void write_trials_csv(const std::string& path, const std::vector<TrialResult>& rows);
void write_trace_csv(const std::string& path, const TrialResult& r);

int run_experiment(const Options& o);
int merge_parts(const Options& o);

}  // namespace ramp::sim
