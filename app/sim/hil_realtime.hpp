// Real time for the HIL physics: the physics thread's priority and CPU, the
// pacing of its 1 ms steps against the wall clock, the clock odometry is
// stamped in, and whether a trial kept to the wall clock closely enough to
// count as the robot's (docs/hil.md "Real time").
#pragma once

#include <sched.h>
#include <time.h>

#include <cstdint>
#include <string>
#include <vector>

#include "app/config/runtime_params.hpp"

namespace ramp::sim {

struct RealTimeStats {
  std::uint64_t steps = 0;
  std::uint64_t late_steps = 0;  // started more than one step (1 ms) after their deadline
  std::uint64_t stalls = 0;      // episodes of more than 10 ms behind the wall clock
  double lateness_median_ms = 0.0, lateness_p99_ms = 0.0, lateness_max_ms = 0.0;
  double sim_per_wall = 0.0;  // simulated seconds per wall second over the run
  double paused_s = 0.0;      // wall time the simulated world stood still after stalls
};

// Beyond these a trial is `invalid`: the bench, not the robot, decided it.
struct RealTimeLimits {
  double max_p99_ms = 5.0;    // lateness p99 of the physics steps
  double max_late_ms = 50.0;  // any one step (a stall the world paused for)
};

// Either field: the default of physics_placement_above().
inline constexpr int kPlacementAuto = -2;

// Where the physics thread runs: a SCHED_FIFO priority (0: SCHED_OTHER) and
// a CPU (-1: any).
struct PhysicsPlacement {
  int fifo_priority = kPlacementAuto;
  int cpu = kPlacementAuto;
};

// The placement beside a ramp on this machine, for each field left at
// kPlacementAuto: one SCHED_FIFO priority above the highest of ramp's
// threads, and the last online CPU (none on a single CPU).
[[nodiscard]] PhysicsPlacement physics_placement_above(const PhysicsPlacement& want,
                                                       const app::RuntimeParams& ramp) noexcept;

// Applies a placement to the calling thread for the lifetime of this object
// and restores the thread's policy and CPU set after. Where the machine
// refuses a step (no CAP_SYS_NICE, a CPU not online) the thread goes on
// without it and note() says so.
class ScopedPhysicsPlacement {
 public:
  explicit ScopedPhysicsPlacement(const PhysicsPlacement& want);
  ~ScopedPhysicsPlacement();
  ScopedPhysicsPlacement(const ScopedPhysicsPlacement&) = delete;
  ScopedPhysicsPlacement& operator=(const ScopedPhysicsPlacement&) = delete;
  // What the thread got, e.g. "SCHED_FIFO 86 on CPU 1".
  [[nodiscard]] const std::string& note() const noexcept { return note_; }
  [[nodiscard]] bool fifo() const noexcept { return fifo_; }

 private:
  int old_policy_ = SCHED_OTHER;
  sched_param old_param_{};
  cpu_set_t old_cpus_{};
  bool fifo_ = false, pinned_ = false;
  std::string note_;
};

// The CPUs a ramp started by the bench may use: every online CPU but the
// physics one when at least three are online; all of them on two (ramp's
// planner needs both, the physics thread takes a few percent of its CPU
// first at its priority). Empty: no restriction.
[[nodiscard]] std::vector<int> ramp_cpus_beside(int physics_cpu);

// Absolute CLOCK_MONOTONIC deadlines one step apart. A step up to
// max_catch_up_s late is caught up (the next ones run at once); a later one
// moves the schedule on by its lateness: the simulated world stands still
// for the stall instead of running faster than real time after it.
class PhysicsPacer {
 public:
  PhysicsPacer(double step_s, double max_catch_up_s) noexcept;
  // Sleeps until the next step's deadline; returns how late it woke [ms].
  float wait_next() noexcept;
  // The sensor clock (CLOCK_REALTIME) at simulated time t_s: the system time
  // at the start, plus t_s, plus the pauses so far. Its intervals are never
  // shorter than the simulated ones, so a stall cannot look like a jump.
  [[nodiscard]] double sensor_stamp_s(double t_s) const noexcept {
    return realtime0_s_ + t_s + paused_s_;
  }
  [[nodiscard]] double start_mono_s() const noexcept { return mono0_s_; }
  [[nodiscard]] double paused_s() const noexcept { return paused_s_; }

 private:
  double step_s_, max_catch_up_s_;
  double mono0_s_, realtime0_s_;
  double paused_s_ = 0.0;
  std::uint64_t k_ = 0;
};

[[nodiscard]] double clock_s(clockid_t id) noexcept;

// late_ms is sorted in place.
[[nodiscard]] RealTimeStats real_time_stats(std::vector<float>& late_ms, double sim_s,
                                            double wall_s, double paused_s);

// "" when the trial kept within the limits, else what it exceeded with the
// figures, e.g. "physics late: p99 12.3 ms > 5 ms".
[[nodiscard]] std::string real_time_verdict(const RealTimeStats& s, const RealTimeLimits& limits);

}  // namespace ramp::sim
