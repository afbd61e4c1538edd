// A child process of the bench (the robot's binary under test): spawned with
// its output in a log file, polled without blocking, stopped with SIGINT
// (then SIGKILL after a grace period) or killed outright for a drill.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace ramp::sim {

class ChildProcess {
 public:
  // Throws std::system_error when it cannot be spawned. cpus: the CPUs it
  // may run on (empty: those of the caller).
  ChildProcess(const std::vector<std::string>& argv, const std::string& log_path,
               const std::vector<int>& cpus = {});
  ~ChildProcess();  // stop(5)
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // False once it has exited (reaped here).
  bool alive() noexcept;
  void send(int signal) noexcept;
  // SIGINT, up to grace_s to exit, then SIGKILL. Returns exit_status().
  int stop(double grace_s) noexcept;
  // Exit code, 128 + signal when killed, -1 while running.
  [[nodiscard]] int exit_status() const noexcept { return exit_; }
  [[nodiscard]] pid_t pid() const noexcept { return pid_; }

 private:
  void reap(int status) noexcept;
  pid_t pid_ = -1;
  int exit_ = -1;
};

}  // namespace ramp::sim
