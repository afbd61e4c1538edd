#include "ramp/rt/tbb_worker_setup.hpp"

#include <pthread.h>
#include <sched.h>

#include <cstdio>
#include <cstring>

namespace ramp::rt {
namespace {

enum Kind { kPriority = 0, kCpus = 1 };

// Which observer already configured this thread (by id: an address can be
// reused by a later observer): TBB calls the entry hook every time a worker
// joins the arena, the syscalls are needed only once.
thread_local std::uint64_t configured_by = 0;

std::uint64_t next_observer_id() noexcept {
  static std::atomic<std::uint64_t> next{1};
  return next.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace

TbbWorkerSetup::TbbWorkerSetup(tbb::task_arena& arena, WorkerAttrs attrs, SetupMode mode)
    : tbb::task_scheduler_observer(arena),
      attrs_(std::move(attrs)),
      mode_(mode),
      id_(next_observer_id()) {
  if (mode_ != SetupMode::kOff) observe(true);
}

TbbWorkerSetup::~TbbWorkerSetup() { observe(false); }

void TbbWorkerSetup::refuse(int kind, const std::string& what) {
  refusals_.fetch_add(1, std::memory_order_relaxed);  // several workers may be refused at once
  if (warned_[kind].exchange(true)) return;
  {
    const std::lock_guard<std::mutex> lock(warnings_mutex_);
    warnings_.push_back(what);
  }
  // Strict mode fails later on the owner's thread (throw_if_refused), so
  // it does not claim to continue.
  if (mode_ == SetupMode::kBestEffort) {
    std::fprintf(stderr, "ramp: warning: %s; continuing without it (use --rt strict to fail)\n",
                 what.c_str());
  }
}

void TbbWorkerSetup::on_scheduler_entry(bool is_worker) {
  if (!is_worker || configured_by == id_) return;
  configured_by = id_;
  const pthread_t self = pthread_self();
  if (!attrs_.name.empty()) pthread_setname_np(self, attrs_.name.substr(0, 15).c_str());
  if (!attrs_.cpus.empty()) {
    cpu_set_t set;
    CPU_ZERO(&set);
    for (int c : attrs_.cpus) {
      if (c >= 0 && c < CPU_SETSIZE) CPU_SET(c, &set);
    }
    const int rc = pthread_setaffinity_np(self, sizeof set, &set);
    if (rc != 0) {
      refuse(kCpus, "TBB workers '" + attrs_.name + "': CPU set: " + std::strerror(rc));
    }
  }
  if (attrs_.fifo_priority > 0) {
    sched_param param{};
    param.sched_priority = attrs_.fifo_priority;
    const int rc = pthread_setschedparam(self, SCHED_FIFO, &param);
    if (rc != 0) {
      refuse(kPriority, "TBB workers '" + attrs_.name + "': SCHED_FIFO priority " +
                            std::to_string(attrs_.fifo_priority) + ": " + std::strerror(rc));
    }
  }
  configured_.fetch_add(1, std::memory_order_relaxed);
}

std::vector<std::string> TbbWorkerSetup::warnings() const {
  const std::lock_guard<std::mutex> lock(warnings_mutex_);
  return warnings_;
}

void TbbWorkerSetup::throw_if_refused() const {
  if (mode_ != SetupMode::kStrict || refusals() == 0) return;
  std::string all;
  for (const auto& w : warnings()) all += (all.empty() ? "" : "; ") + w;
  throw SetupError("real-time set-up (strict): " + all);
}

}  // namespace ramp::rt
