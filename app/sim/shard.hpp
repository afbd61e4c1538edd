// Which part of an experiment this process runs: --shard I/N, or the task of
// an array job when it is not given. Slurm: SLURM_ARRAY_TASK_ID (less
// SLURM_ARRAY_TASK_MIN, over SLURM_ARRAY_TASK_STEP) of SLURM_ARRAY_TASK_COUNT;
// a Kubernetes Indexed Job: JOB_COMPLETION_INDEX of RAMP_SHARD_COUNT (the
// Job's completions; Kubernetes does not pass them to the pod, the manifest
// sets it: docs/cluster/). Configuration time: throws app::ConfigError.
#pragma once

#include <optional>
#include <string>

namespace ramp::sim {

struct Shard {
  int index = 0, count = 1;  // every count-th trial from index
  std::string from;          // "--shard", "SLURM_ARRAY_TASK_ID", "JOB_COMPLETION_INDEX"
};

inline constexpr int kMaxShards = 100000;

// "I/N" with 0 <= I < N <= kMaxShards; CLI::ValidationError naming `flag`.
Shard parse_shard(const std::string& flag, const std::string& text);
// nullopt outside an array job (neither SLURM_ARRAY_TASK_ID nor
// JOB_COMPLETION_INDEX set).
std::optional<Shard> shard_from_environment();

}  // namespace ramp::sim
