#include "app/sim/child_process.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <system_error>
#include <thread>

extern char** environ;

namespace ramp::sim {

namespace {

// Sets the calling thread's CPU set for its lifetime (a spawned child
// inherits it), then gives the old one back.
class ScopedCpus {
 public:
  explicit ScopedCpus(const std::vector<int>& cpus) : set_(!cpus.empty()) {
    if (!set_) return;
    CPU_ZERO(&old_);
    (void)pthread_getaffinity_np(pthread_self(), sizeof old_, &old_);
    cpu_set_t want;
    CPU_ZERO(&want);
    for (int c : cpus) CPU_SET(c, &want);
    set_ = pthread_setaffinity_np(pthread_self(), sizeof want, &want) == 0;
  }
  ~ScopedCpus() {
    if (set_) (void)pthread_setaffinity_np(pthread_self(), sizeof old_, &old_);
  }
  ScopedCpus(const ScopedCpus&) = delete;
  ScopedCpus& operator=(const ScopedCpus&) = delete;

 private:
  bool set_;
  cpu_set_t old_{};
};

}  // namespace

ChildProcess::ChildProcess(const std::vector<std::string>& argv, const std::string& log_path,
                           const std::vector<int>& cpus) {
  const ScopedCpus placement(cpus);
  std::vector<std::string> args = argv;
  std::vector<char*> cargv;
  for (auto& a : args) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  const int rc = posix_spawn(&pid_, cargv[0], &fa, nullptr, cargv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw std::system_error(rc, std::generic_category(), "spawn " + argv.front());
}

ChildProcess::~ChildProcess() { (void)stop(5.0); }

void ChildProcess::reap(int status) noexcept {
  exit_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

bool ChildProcess::alive() noexcept {
  if (exit_ >= 0) return false;
  int status = 0;
  if (waitpid(pid_, &status, WNOHANG) != pid_) return true;
  reap(status);
  return false;
}

void ChildProcess::send(int signal) noexcept {
  if (alive()) (void)kill(pid_, signal);
}

int ChildProcess::stop(double grace_s) noexcept {
  if (!alive()) return exit_;
  (void)kill(pid_, SIGINT);
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_s);
  while (alive() && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (alive()) {
    (void)kill(pid_, SIGKILL);
    int status = 0;
    if (waitpid(pid_, &status, 0) == pid_) reap(status);
  }
  return exit_;
}

}  // namespace ramp::sim
