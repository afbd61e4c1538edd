// The ramp-sim command line, on CLI11 like `ramp` (app/cli/arg_parse.hpp):
// add_command_options() gives each command its options (and so its --help),
// finish_options() the checks across options and, for an experiment without
// --shard, the shard of a Slurm or Kubernetes array job (shard.hpp).
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "app/config/runtime_params.hpp"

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
  std::string shard_from;    // where the shard came from: "--shard", an environment variable
  double alpha_scale = 0.0;  // 0: default_alpha_scale()
  bool figures = true;
  bool resume = false;             // experiment: skip the trials already in trials.csv
  std::vector<std::string> parts;  // merge: the part directories
  // hil
  std::string ramp_binary;  // empty: the ramp built with ramp-sim
  bool sil = true;          // also the SIL trial, and the comparison
  bool frames = false;      // the robot's map and plan as pictures
  bool record = false;      // hil: the trial to MCAP (the robot's topics, the ground truth)
  std::optional<int> physics_priority, physics_cpu;  // unset: above ramp's, the last CPU
  app::RtMode ramp_rt = app::RtMode::kBestEffort;    // hil: ramp's runtime.rt_mode, as on a robot
  double max_p99_late_ms = 5.0, max_late_ms = 50.0;  // beyond: the trial is invalid
  // hil --target-*: a ramp on another computer (lidar empty: ramp-sim starts it)
  std::string target_lidar_address;
  int target_lidar_port = 0;
  std::string target_can, target_can_socket, target_dds;
};

// Adds the options of `command` (check-scenario, run, sample-family,
// experiment, merge, hil) to `app`, storing into `o`; logic_error for another.
void add_command_options(CLI::App& app, const std::string& command, Options& o);
// After a parse: which scenario the command runs (--scenario or --family, as
// the command allows) and the shard. Throws app::ConfigError.
void finish_options(const std::string& command, Options& o);
// The whole parse of args (args[0]: the command), for tests and in-process
// callers; a usage error throws app::ConfigError with CLI11's message.
Options parse_options(const std::vector<std::string>& args);

}  // namespace ramp::sim
