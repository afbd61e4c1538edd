#include "app/sim/hil_realtime.hpp"

#include <pthread.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace ramp::sim {
namespace {

int online_cpus() noexcept { return static_cast<int>(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN))); }

std::string fixed(double v, int digits) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

}  // namespace

double clock_s(clockid_t id) noexcept {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

PhysicsPlacement physics_placement_above(const PhysicsPlacement& want,
                                         const app::RuntimeParams& ramp) noexcept {
  PhysicsPlacement p = want;
  if (p.fifo_priority == kPlacementAuto) {
    const int highest = std::max({ramp.planner_priority, ramp.mapper_priority, ramp.lidar_priority,
                                  ramp.planner_workers_priority});
    p.fifo_priority = std::min(99, highest + 1);
  }
  if (p.cpu == kPlacementAuto) {
    const int cpus = online_cpus();
    p.cpu = cpus >= 2 ? cpus - 1 : -1;
  }
  return p;
}

ScopedPhysicsPlacement::ScopedPhysicsPlacement(const PhysicsPlacement& want) {
  const pthread_t self = pthread_self();
  (void)pthread_getschedparam(self, &old_policy_, &old_param_);
  CPU_ZERO(&old_cpus_);
  (void)pthread_getaffinity_np(self, sizeof old_cpus_, &old_cpus_);
  if (want.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(want.cpu, &set);
    const int rc = pthread_setaffinity_np(self, sizeof set, &set);
    pinned_ = rc == 0;
    note_ = pinned_
                ? "on CPU " + std::to_string(want.cpu)
                : "not pinned (CPU " + std::to_string(want.cpu) + ": " + std::strerror(rc) + ")";
  } else {
    note_ = "on any CPU";
  }
  if (want.fifo_priority > 0) {
    sched_param p{};
    p.sched_priority = want.fifo_priority;
    const int rc = pthread_setschedparam(self, SCHED_FIFO, &p);
    fifo_ = rc == 0;
    note_ = (fifo_ ? "SCHED_FIFO " + std::to_string(want.fifo_priority)
                   : "SCHED_OTHER (SCHED_FIFO " + std::to_string(want.fifo_priority) +
                         " refused: " + std::strerror(rc) +
                         "; grant CAP_SYS_NICE or an rtprio limit)") +
            " " + note_;
  } else {
    note_ = "SCHED_OTHER " + note_;
  }
}

ScopedPhysicsPlacement::~ScopedPhysicsPlacement() {
  const pthread_t self = pthread_self();
  if (fifo_) (void)pthread_setschedparam(self, old_policy_, &old_param_);
  if (pinned_) (void)pthread_setaffinity_np(self, sizeof old_cpus_, &old_cpus_);
}

std::vector<int> ramp_cpus_beside(int physics_cpu) {
  const int cpus = online_cpus();
  std::vector<int> out;
  if (physics_cpu < 0 || cpus < 3) return out;
  for (int c = 0; c < cpus; ++c) {
    if (c != physics_cpu) out.push_back(c);
  }
  return out;
}

PhysicsPacer::PhysicsPacer(double step_s, double max_catch_up_s) noexcept
    : step_s_(step_s),
      max_catch_up_s_(max_catch_up_s),
      mono0_s_(clock_s(CLOCK_MONOTONIC)),
      realtime0_s_(clock_s(CLOCK_REALTIME)) {}

float PhysicsPacer::wait_next() noexcept {
  ++k_;
  const double deadline_s = mono0_s_ + paused_s_ + static_cast<double>(k_) * step_s_;
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(std::floor(deadline_s));
  ts.tv_nsec = static_cast<long>((deadline_s - std::floor(deadline_s)) * 1e9);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
  }
  const double late_s = clock_s(CLOCK_MONOTONIC) - deadline_s;
  if (late_s > max_catch_up_s_) paused_s_ += late_s;
  return static_cast<float>(late_s * 1e3);
}

RealTimeStats real_time_stats(std::vector<float>& late_ms, double sim_s, double wall_s,
                              double paused_s) {
  RealTimeStats r;
  r.steps = late_ms.size();
  r.late_steps = static_cast<std::uint64_t>(
      std::count_if(late_ms.begin(), late_ms.end(), [](float v) { return v > 1.0f; }));
  for (std::size_t i = 0; i < late_ms.size(); ++i) {
    r.stalls += late_ms[i] > 10.0f && (i == 0 || late_ms[i - 1] <= 10.0f);
  }
  if (!late_ms.empty()) {
    std::sort(late_ms.begin(), late_ms.end());
    r.lateness_median_ms = late_ms[late_ms.size() / 2];
    r.lateness_p99_ms = late_ms[static_cast<std::size_t>(0.99 * (late_ms.size() - 1))];
    r.lateness_max_ms = late_ms.back();
  }
  r.sim_per_wall = wall_s > 0 ? sim_s / wall_s : 0.0;
  r.paused_s = paused_s;
  return r;
}

std::string real_time_verdict(const RealTimeStats& s, const RealTimeLimits& limits) {
  std::string why;
  if (s.lateness_p99_ms > limits.max_p99_ms) {
    why = "p99 " + fixed(s.lateness_p99_ms, 2) + " ms > " + fixed(limits.max_p99_ms, 1) + " ms";
  }
  if (s.lateness_max_ms > limits.max_late_ms) {
    why += (why.empty() ? "" : "; ") + std::string("max ") + fixed(s.lateness_max_ms, 1) +
           " ms > " + fixed(limits.max_late_ms, 1) + " ms (" + std::to_string(s.stalls) +
           " stalls, world paused " + fixed(s.paused_s, 3) + " s)";
  }
  return why.empty() ? "" : "physics late: " + why;
}

}  // namespace ramp::sim
