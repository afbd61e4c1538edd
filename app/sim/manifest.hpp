// manifest.json: what an experiment's part ran, written before its first
// trial. "experiment" is what every part of one experiment shares (the
// build's commit, the scenario or family with the SHA-256 of its file, the
// pipelines, the seeds, the risk scale); "robot_configs" the name and SHA-256
// of each robot config this part's trials load (a family's shards may load
// different ones: a config two parts name must have the same digest in
// both). --resume and `merge` refuse parts that differ in either. "shard"
// says which part this is; "files" where the inputs were read (paths differ
// between machines, so they are not compared).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/sim/options.hpp"
#include "app/sim/trials_table.hpp"

namespace ramp::sim {

inline constexpr const char* kManifestFile = "manifest.json";

struct ManifestInputs {
  std::string source_kind;  // "scenario" or "family"
  std::string source_file, source_name;
  struct RobotConfig {
    std::string name;  // its path in the repository, else its file name
    std::string path;
  };
  std::vector<RobotConfig> robot_configs;  // the files the trials load
};

nlohmann::json experiment_manifest(const Options& o, const ManifestInputs& in);
void write_manifest(const std::string& dir, const nlohmann::json& m);
// app::ConfigError naming the file when it is missing or not a manifest.
nlohmann::json read_manifest(const std::string& dir);
// "" when a and b describe the same experiment (and a robot config both
// name has one digest), else the first difference:
// "experiment.pipelines: [\"p1\"] in A, [\"p2\"] in B".
std::string experiment_difference(const nlohmann::json& a, const std::string& a_name,
                                  const nlohmann::json& b, const std::string& b_name);

// Every trial of the manifest's experiment, in its order (each pipeline's
// seeds in turn), with the shard of `shard_count` that runs it.
struct PlannedTrial {
  TrialKey key;
  int shard = 0;
};
std::vector<PlannedTrial> planned_trials(const std::vector<std::string>& pipelines, int trials,
                                         std::uint64_t first_seed, int shard_count);
std::vector<PlannedTrial> planned_trials(const nlohmann::json& manifest);

// The build's commit ("<sha>", "<sha>-dirty", or "unknown" outside git).
const char* source_commit() noexcept;
// SHA-256 of a file's bytes, hex (`sha256sum FILE`); std::runtime_error when unreadable.
std::string file_sha256(const std::string& path);

}  // namespace ramp::sim
