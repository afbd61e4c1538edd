// Thread and process set-up for real-time work: name, CPU affinity,
// SCHED_FIFO priority, stack size, mlockall and prefaulting.
//
// Every step is best-effort by default: when the machine refuses it (no
// CAP_SYS_NICE, no memlock limit: CI and dev machines), one clear warning is
// printed and the process goes on. Strict mode fails instead. All of this is
// configuration time: it allocates, prints and may throw.
#pragma once

#include <pthread.h>

#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace ramp::rt {

enum class SetupMode { kOff, kBestEffort, kStrict };

struct ThreadAttrs {
  std::string name = "ramp";   // <= 15 characters (Linux limit)
  int cpu = -1;                // -1: no pinning
  int fifo_priority = 0;       // 0: SCHED_OTHER; 1..99: SCHED_FIFO
  std::size_t stack_bytes = 8u << 20;
  std::size_t prefault_stack_bytes = 256u << 10;  // touched at start so no page faults later
};

// What set-up achieved, for the status report.
struct SetupReport {
  bool memory_locked = false;
  bool fifo = false;
  bool pinned = false;
  std::vector<std::string> warnings;
};

class SetupError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Process-wide, once, before the real-time threads start: mlockall(current|
// future), no heap trimming or mmap allocations (so freed memory stays
// mapped and locked), and prefaults `heap_prefault_bytes` of heap.
SetupReport setup_process_memory(SetupMode mode, std::size_t heap_prefault_bytes = 64u << 20);

// A started thread that runs `body` after applying attrs inside the new thread.
// Joins on destruction. Throws SetupError in strict mode when a step fails
// (the thread then does not run body).
class RtThread {
 public:
  RtThread(ThreadAttrs attrs, SetupMode mode, std::function<void()> body);
  ~RtThread();
  RtThread(const RtThread&) = delete;
  RtThread& operator=(const RtThread&) = delete;

  void join();
  [[nodiscard]] const SetupReport& report() const noexcept { return report_; }

 private:
  static void* trampoline(void* self);
  void run_in_thread();

  ThreadAttrs attrs_;
  SetupMode mode_;
  std::function<void()> body_;
  SetupReport report_;
  pthread_t handle_{};
  bool joinable_ = false;
  // Start-up handshake: the creator waits until the thread has applied its
  // attributes, so report() is complete and strict failures surface here.
  int setup_pipe_[2] = {-1, -1};
  bool setup_ok_ = false;
};

// Applies attrs to the calling thread (used by RtThread; exposed for the main
// thread). Appends failures to report.warnings; returns false if any failed.
bool apply_thread_attrs(const ThreadAttrs& attrs, SetupReport& report);

}  // namespace ramp::rt
