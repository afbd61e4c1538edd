// Variable-horizon MPPI with 3D risk constraints (sections III-IV of the paper).
//
// Threading: construct and configure on any thread; plan() and evaluate() from
// one thread at a time. plan() runs its rollouts in its own tbb::task_arena of
// PlannerParams::threads slots, so it never competes for more cores than that.
// Real-time: after the first plan() (or reserve_map() with the largest map),
// plan() and evaluate() allocate nothing, take no lock, log nothing and throw nothing.
#pragma once

#include <oneapi/tbb/task_arena.h>

#include <cstdint>
#include <memory>
#include <span>

#include "ramp/core/plan/planner_params.hpp"
#include "ramp/core/plan/trajectory.hpp"
#include "ramp/core/terrain_map.hpp"

namespace ramp::core {

// One state of a sampled rollout as exported for viewing (copy_rollouts).
struct RolloutPoint {
  float x_m = 0.0f, y_m = 0.0f;  // map frame
  float cost = 0.0f;             // the rollout's total; +inf when infeasible
  std::uint32_t rollout = 0;     // sample index k
};

class Planner {
 public:
  // Sizes every buffer. Throws std::invalid_argument on parameters it cannot use.
  Planner(const PlannerParams& planner, const VehicleParams& vehicle, const RiskParams& risk);
  ~Planner();
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  // Optional: pre-sizes the packed map so even the first plan() does not allocate.
  void reserve_map(int width, int height);

  // One planning cycle: warm start (the last sequence shifted by one step),
  // PlannerParams::iterations MPPI iterations, then the returned trajectory.
  // Call once per period 1 / rate_hz with the latest map snapshot and state.
  // Never returns a non-finite command: on kAllInfeasible or kBadInput the
  // trajectory is a controlled stop (wheels ramped to zero at the wheel
  // acceleration limit).
  PlanStatus plan(const TerrainMap& map, const VehicleState& state, const GoalPoint& goal) noexcept;

  [[nodiscard]] const Trajectory& trajectory() const noexcept;
  // The wheel speeds to command now (points[1] of trajectory()).
  [[nodiscard]] float command_left_mps() const noexcept;
  [[nodiscard]] float command_right_mps() const noexcept;

  // Forgets the warm start (new goal far away, after a stop by the operator...).
  void reset() noexcept;

  // Cost of one given control sequence (steps() values per wheel), exactly as
  // the rollouts compute it. For tests and tools. Bad input (non-finite state
  // or goal, null controls, empty or malformed map) gives status kBadInput,
  // total +inf and no violation bits.
  RolloutCost evaluate(const TerrainMap& map, const VehicleState& state, const GoalPoint& goal,
                       const float* v_left_mps, const float* v_right_mps) noexcept;

  // Viewing: `count` of the last iteration's sampled rollouts, evenly spaced
  // over the samples, each as its states 0, step_stride, 2 step_stride, ...
  // (rollout_points() of them), re-integrated from the wheel speeds the
  // kernel applied. Whole rollouts only; returns the points written (0 before
  // the first plan and after bad input). No allocation: caller's buffer.
  std::size_t copy_rollouts(std::span<RolloutPoint> out, int count, int step_stride) const noexcept;
  [[nodiscard]] int rollout_points(int step_stride) const noexcept;

  [[nodiscard]] int steps() const noexcept;    // rollout steps N = horizon * rate
  [[nodiscard]] int samples() const noexcept;  // K, rounded up to the lane block
  // Sample-steps per iteration, for throughput figures.
  [[nodiscard]] std::int64_t sample_steps() const noexcept;
  // The arena plan() runs in, for the caller's worker set-up (priority, CPU
  // set: a tbb::task_scheduler_observer). Configuration time.
  [[nodiscard]] tbb::task_arena& arena() noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ramp::core
