// What the DDS end-to-end tests share: reading and editing a config text,
// spawning the binary (or a helper) with its output in a log file, and
// taking every sample a reader holds.
#pragma once

#include <dds/dds.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/types.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

extern char** environ;

namespace ramp::app::dds::support {

inline std::string read_file(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// Replaces the first `from` (which must be there) by `to`.
inline void replace(std::string& text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
}

// Runs args[0] with stdout and stderr into log_path; `env` entries
// ("NAME=value") replace this process's variables of the same name;
// stdin_fd >= 0 becomes the child's stdin. Returns the child's pid (0: not
// started).
inline pid_t spawn_logged(std::vector<std::string> args, const std::string& log_path,
                          const std::vector<std::string>& env = {}, int stdin_fd = -1) {
  std::vector<std::string> vars = env;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string var = *e;
    bool replaced = false;
    for (const auto& v : env) replaced |= var.substr(0, var.find('=')) == v.substr(0, v.find('='));
    if (!replaced) vars.push_back(var);
  }
  std::vector<char*> argv, envp;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  for (auto& v : vars) envp.push_back(v.data());
  envp.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  if (stdin_fd >= 0) posix_spawn_file_actions_adddup2(&fa, stdin_fd, 0);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  return rc == 0 ? pid : 0;
}

// Takes what `reader` holds; f(msg) or f(msg, publish-to-take age in ns).
template <class Msg, class F>
void take_all(dds_entity_t reader, F&& f) {
  void* samples[8] = {};
  dds_sample_info_t infos[8];
  const dds_return_t n = dds_take(reader, samples, infos, 8, 8);
  const std::int64_t now = dds_time();
  for (dds_return_t i = 0; i < n; ++i) {
    if (!infos[i].valid_data) continue;
    const Msg& m = *static_cast<const Msg*>(samples[i]);
    if constexpr (std::is_invocable_v<F, const Msg&, std::int64_t>) {
      f(m, now - infos[i].source_timestamp);
    } else {
      f(m);
    }
  }
  if (n > 0) (void)dds_return_loan(reader, samples, n);
}

}  // namespace ramp::app::dds::support
