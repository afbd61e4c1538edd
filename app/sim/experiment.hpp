// The experiment: trials of every pipeline on the same seeds, side by side
// on the cores, written as trials.csv (a row appended as each trial ends),
// per-trial traces, manifest.json (written first: what runs), summary.md (the
// paper's table with 95% confidence intervals) and the figures. --shard i/n
// (or an array job's task) runs every n-th trial; --resume keeps the trials
// already in trials.csv; `merge` joins the parts of one manifest, refusing
// duplicate and missing trials. With --family, trial i samples its scenario
// from seed S + i and every pipeline runs that same scenario; trials.csv gets
// a column per sampled dimension and factors.md / factors.csv the rates by
// factor.
#pragma once

#include <string>

#include "app/config/settings.hpp"
#include "app/sim/options.hpp"
#include "app/sim/scenario.hpp"
#include "app/sim/trial_files.hpp"

namespace ramp::sim {

// The repository root (figures script, robot configs named in scenarios).
std::string repo_root();
// The robot config a trial loads: --config, else the scenario's robot_config.
std::string robot_config_path(const Options& o, const Scenario& s);
app::Settings load_robot(const Options& o, const Scenario& s);

int run_experiment(const Options& o);
// ramp-sim sample-family F --seed N [--out FILE].
int sample_family_command(const Options& o);
int merge_parts(const Options& o);

}  // namespace ramp::sim
