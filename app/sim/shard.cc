#include "app/sim/shard.hpp"

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdlib>

#include "app/config/settings.hpp"

namespace ramp::sim {
namespace {

// A whole number in lo..hi spelling all of `text`.
std::optional<long long> whole(const std::string& text, long long lo, long long hi) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno == ERANGE || v < lo || v > hi) return std::nullopt;
  return v;
}

// An environment variable's whole number; nullopt when unset, refused
// naming the variable when it is not a number in lo..hi.
std::optional<long long> env_number(const char* name, long long lo, long long hi) {
  const char* v = std::getenv(name);
  if (v == nullptr) return std::nullopt;
  const auto n = whole(v, lo, hi);
  if (!n) {
    throw app::ConfigError({std::string(name) + ": found '" + v + "', allowed: a whole number in " +
                            std::to_string(lo) + ".." + std::to_string(hi)});
  }
  return n;
}

std::optional<Shard> slurm_shard() {
  const auto id = env_number("SLURM_ARRAY_TASK_ID", 0, 1LL << 31);
  if (!id) return std::nullopt;
  const auto count = env_number("SLURM_ARRAY_TASK_COUNT", 1, kMaxShards);
  if (!count) {
    throw app::ConfigError(
        {"SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not, allowed: both (an "
         "sbatch --array job) or --shard I/N"});
  }
  const long long min = env_number("SLURM_ARRAY_TASK_MIN", 0, 1LL << 31).value_or(0);
  const long long step = env_number("SLURM_ARRAY_TASK_STEP", 1, 1LL << 31).value_or(1);
  const long long index = (*id - min) / step;
  if (*id < min || (*id - min) % step != 0 || index >= *count) {
    throw app::ConfigError({"SLURM_ARRAY_TASK_ID " + std::to_string(*id) + " is not task 0.." +
                            std::to_string(*count - 1) + " of an array from " +
                            std::to_string(min) + " in steps of " + std::to_string(step) +
                            ", allowed: an evenly spaced array, e.g. --array=0-" +
                            std::to_string(*count - 1)});
  }
  return Shard{static_cast<int>(index), static_cast<int>(*count), "SLURM_ARRAY_TASK_ID"};
}

std::optional<Shard> kubernetes_shard() {
  const auto index = env_number("JOB_COMPLETION_INDEX", 0, kMaxShards - 1);
  if (!index) return std::nullopt;
  const auto count = env_number("RAMP_SHARD_COUNT", 1, kMaxShards);
  if (!count) {
    throw app::ConfigError(
        {"JOB_COMPLETION_INDEX is set (a Kubernetes Indexed Job) but RAMP_SHARD_COUNT is not, "
         "allowed: RAMP_SHARD_COUNT set to the Job's completions, or --shard I/N"});
  }
  if (*index >= *count) {
    throw app::ConfigError({"JOB_COMPLETION_INDEX " + std::to_string(*index) +
                            ": allowed: below RAMP_SHARD_COUNT " + std::to_string(*count)});
  }
  return Shard{static_cast<int>(*index), static_cast<int>(*count), "JOB_COMPLETION_INDEX"};
}

}  // namespace

Shard parse_shard(const std::string& flag, const std::string& text) {
  const auto slash = text.find('/');
  const auto count =
      slash == std::string::npos ? std::nullopt : whole(text.substr(slash + 1), 1, kMaxShards);
  const auto index = count ? whole(text.substr(0, slash), 0, *count - 1) : std::nullopt;
  if (!index) {
    throw CLI::ValidationError(
        flag, "wants I/N, 0 <= I < N <= " + std::to_string(kMaxShards) + ", found '" + text + "'");
  }
  return Shard{static_cast<int>(*index), static_cast<int>(*count), flag};
}

std::optional<Shard> shard_from_environment() {
  if (auto s = slurm_shard()) return s;
  return kubernetes_shard();
}

}  // namespace ramp::sim
