#include "ramp/rt/thread_setup.hpp"

#include <malloc.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

namespace ramp::rt {
namespace {

std::string errno_text(int err) { return std::string(std::strerror(err)); }

// One warning per failed step, then either go on or fail.
void refuse(SetupMode mode, SetupReport& report, const std::string& what) {
  if (mode == SetupMode::kStrict) throw SetupError("real-time set-up (strict): " + what);
  std::fprintf(stderr, "ramp: warning: %s; continuing without it (use --rt strict to fail)\n",
               what.c_str());
  report.warnings.push_back(what);
}

// Touch the stack so its pages are resident before the loop starts.
[[gnu::noinline]] void prefault_stack(std::size_t bytes) {
  volatile unsigned char* probe = static_cast<unsigned char*>(alloca(bytes));
  for (std::size_t i = 0; i < bytes; i += 4096) probe[i] = 0;
}

}  // namespace

SetupReport setup_process_memory(SetupMode mode, std::size_t heap_prefault_bytes) {
  SetupReport report;
  if (mode == SetupMode::kOff) return report;
  // Keep freed heap mapped (it is locked) and serve big blocks from the heap,
  // not fresh mmaps that would fault on first touch.
  mallopt(M_TRIM_THRESHOLD, -1);
  mallopt(M_MMAP_MAX, 0);
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    refuse(mode, report,
           "mlockall(MCL_CURRENT|MCL_FUTURE) failed: " + errno_text(errno) +
               " (raise RLIMIT_MEMLOCK or grant CAP_IPC_LOCK)");
  } else {
    report.memory_locked = true;
  }
  if (heap_prefault_bytes > 0) {
    // Fault in heap pages once, then give them back to malloc (not to the
    // kernel: trimming is off), so later allocations at start-up reuse them.
    auto* block = static_cast<unsigned char*>(std::malloc(heap_prefault_bytes));
    if (block != nullptr) {
      for (std::size_t i = 0; i < heap_prefault_bytes; i += 4096) block[i] = 1;
      std::free(block);
    }
  }
  return report;
}

bool apply_thread_attrs(const ThreadAttrs& attrs, SetupReport& report) {
  bool ok = true;
  const pthread_t self = pthread_self();
  if (!attrs.name.empty()) {
    const std::string name = attrs.name.substr(0, 15);
    pthread_setname_np(self, name.c_str());
  }
  if (attrs.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(attrs.cpu, &set);
    const int rc = pthread_setaffinity_np(self, sizeof(set), &set);
    if (rc != 0) {
      report.warnings.push_back("thread '" + attrs.name + "': pinning to CPU " +
                                std::to_string(attrs.cpu) + " failed: " + errno_text(rc));
      ok = false;
    } else {
      report.pinned = true;
    }
  }
  if (attrs.fifo_priority > 0) {
    sched_param param{};
    param.sched_priority = attrs.fifo_priority;
    const int rc = pthread_setschedparam(self, SCHED_FIFO, &param);
    if (rc != 0) {
      report.warnings.push_back("thread '" + attrs.name + "': SCHED_FIFO priority " +
                                std::to_string(attrs.fifo_priority) + " refused: " +
                                errno_text(rc) + " (grant CAP_SYS_NICE or an rtprio limit)");
      ok = false;
    } else {
      report.fifo = true;
    }
  }
  if (attrs.prefault_stack_bytes > 0 && attrs.prefault_stack_bytes < attrs.stack_bytes / 2) {
    prefault_stack(attrs.prefault_stack_bytes);
  }
  return ok;
}

RtThread::RtThread(ThreadAttrs attrs, SetupMode mode, std::function<void()> body)
    : attrs_(std::move(attrs)), mode_(mode), body_(std::move(body)) {
  if (pipe(setup_pipe_) != 0) throw SetupError("pipe: " + errno_text(errno));
  pthread_attr_t pattr;
  pthread_attr_init(&pattr);
  pthread_attr_setstacksize(&pattr, attrs_.stack_bytes);
  const int rc = pthread_create(&handle_, &pattr, &RtThread::trampoline, this);
  pthread_attr_destroy(&pattr);
  if (rc != 0) {
    close(setup_pipe_[0]);
    close(setup_pipe_[1]);
    throw SetupError("thread '" + attrs_.name + "': pthread_create failed: " + errno_text(rc));
  }
  joinable_ = true;
  char verdict = 0;
  while (read(setup_pipe_[0], &verdict, 1) < 0 && errno == EINTR) {
  }
  close(setup_pipe_[0]);
  close(setup_pipe_[1]);
  setup_ok_ = verdict == 'y';
  // Strict mode fails below: it must not claim to continue first.
  if (mode_ == SetupMode::kBestEffort) {
    for (const auto& w : report_.warnings) {
      std::fprintf(stderr, "ramp: warning: %s; continuing without it (use --rt strict to fail)\n",
                   w.c_str());
    }
  }
  if (!setup_ok_) {
    join();
    std::string all;
    for (const auto& w : report_.warnings) all += (all.empty() ? "" : "; ") + w;
    throw SetupError("real-time set-up (strict): " + all);
  }
}

RtThread::~RtThread() { join(); }

void RtThread::join() {
  if (joinable_) {
    pthread_join(handle_, nullptr);
    joinable_ = false;
  }
}

void* RtThread::trampoline(void* self) {
  static_cast<RtThread*>(self)->run_in_thread();
  return nullptr;
}

void RtThread::run_in_thread() {
  bool ok = true;
  if (mode_ != SetupMode::kOff) {
    ok = apply_thread_attrs(attrs_, report_);
  } else if (!attrs_.name.empty()) {
    pthread_setname_np(pthread_self(), attrs_.name.substr(0, 15).c_str());
  }
  const bool run = ok || mode_ != SetupMode::kStrict;
  const char verdict = run ? 'y' : 'n';
  // After this write the creator owns report_ again until join.
  (void)!write(setup_pipe_[1], &verdict, 1);
  if (run) body_();
}

}  // namespace ramp::rt
