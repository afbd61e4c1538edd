// MPPI driver: buffers, the TBB arena, weights, update, warm start and the
// returned trajectory. The per-step work is in kernel/rollout_kernel.hpp.
#include "ramp/core/plan/planner.hpp"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/partitioner.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "kernel/batch.hpp"
#include "kernel/kernel_setup.hpp"
#include "kernel/rollout_kernel.hpp"
#include "ramp/core/plan/planner_map.hpp"
#include "savitzky_golay.hpp"

namespace ramp::core {
namespace {

using plan_detail::Block;
using plan_detail::KernelConfig;
using plan_detail::KernelCycle;
using plan_detail::kLanes;
using plan_detail::pick_block;
using plan_detail::Recorder;

constexpr int kStepsPerTask = 8;  // steps per task of the weighted update

bool finite_state(const VehicleState& s) noexcept {
  return std::isfinite(s.x_m) && std::isfinite(s.y_m) && std::isfinite(s.yaw_rad) &&
         std::isfinite(s.v_left_mps) && std::isfinite(s.v_right_mps);
}

float wrap_pi(float a) noexcept {
  const double w = std::remainder(static_cast<double>(a), 2.0 * std::numbers::pi);
  return static_cast<float>(w);
}

}  // namespace

struct Planner::Impl {
  PlannerParams params;
  VehicleParams vehicle;
  RiskParams risk;
  plan_detail::KernelSizes sizes;
  int steps = 0;
  int samples = 0;
  float dt_s = 0.05f;
  float track_eff_m = 1.0f;
  KernelConfig kernel;  // what the rollouts read that no cycle changes
  PlannerMap map;
  std::vector<float> mean_left, mean_right;                  // the control sequence, steps
  std::vector<float> applied_left, applied_right;            // [t * samples + k]
  std::vector<float> cost, weight;                           // samples
  std::vector<std::uint32_t> violations;                     // samples: kViolation* bits
  std::vector<float> rec_x, rec_y, rec_yaw, rec_vl, rec_vr;  // steps + 1
  std::vector<float> seed;                                   // steps: a cold-start candidate
  plan_detail::SavitzkyGolay smoother;
  Trajectory trajectory;
  tbb::task_arena arena;
  std::uint32_t iteration = 0;
  bool warm = false;

  Impl(const PlannerParams& p, const VehicleParams& v, const RiskParams& r)
      : params(p),
        vehicle(v),
        risk(r),
        sizes(plan_detail::kernel_sizes(p, v, kLanes)),
        steps(sizes.steps),
        samples(sizes.samples),
        dt_s(sizes.dt_s),
        track_eff_m(sizes.track_eff_m),
        kernel(plan_detail::make_kernel_config(p, v, r, sizes)),
        smoother(p.smoothing_half_window, std::max(steps, 1)),
        arena(std::max(p.threads, 1)) {
    if (steps < 1 || steps > 100000) throw std::invalid_argument("planner: horizon_s * rate_hz");
    if (!(track_eff_m > 0.0f)) throw std::invalid_argument("planner: effective track width");
    const auto n = static_cast<std::size_t>(steps);
    const auto nk = n * static_cast<std::size_t>(samples);
    mean_left.assign(n, 0.0f);
    mean_right.assign(n, 0.0f);
    applied_left.assign(nk, 0.0f);
    applied_right.assign(nk, 0.0f);
    cost.assign(static_cast<std::size_t>(samples), 0.0f);
    weight.assign(static_cast<std::size_t>(samples), 0.0f);
    violations.assign(static_cast<std::size_t>(samples), 0u);
    for (auto* b : {&rec_x, &rec_y, &rec_yaw, &rec_vl, &rec_vr}) b->assign(n + 1, 0.0f);
    seed.assign(n, 0.0f);
    trajectory.points.assign(n + 1, TrajectoryPoint{});
    trajectory.dt_s = dt_s;
  }

  bool build_map(const TerrainMap& terrain) noexcept {
    bool ok = false;
    arena.execute([&] { ok = map.build(terrain, params, risk); });
    return ok;
  }

  KernelCycle cycle(const VehicleState& st, const GoalPoint& goal) const noexcept {
    return plan_detail::make_kernel_cycle(params, risk, map, st, goal, mean_left.data(),
                                          mean_right.data());
  }

  // Runs one sequence (no noise) through the kernel.
  template <bool kRecord>
  RolloutCost run_one(const KernelCycle& base, const float* left, const float* right) noexcept {
    KernelCycle in = base;
    in.mean_left = left;
    in.mean_right = right;
    RolloutCost out;
    float c = 0.0f;
    Recorder rec{rec_x.data(), rec_y.data(), rec_yaw.data(), rec_vl.data(), rec_vr.data()};
    const Recorder* r = kRecord ? &rec : nullptr;
    const Block one =
        pick_block<1, false, false>(params.cost, plan_detail::kernel_rules(kernel, in));
    one(kernel, in, 0, &c, nullptr, nullptr, nullptr, &out, r);
    return out;
  }

  void rollouts(const KernelCycle& in) noexcept {
    // One kernel for the whole batch, picked once (the cost and the optional rules).
    const Block block =
        pick_block<kLanes, true, true>(params.cost, plan_detail::kernel_rules(kernel, in));
    arena.execute([&] {
      plan_detail::for_each_block(samples, [&](int k0) {
        block(kernel, in, k0, cost.data() + k0, applied_left.data(), applied_right.data(),
              violations.data(), nullptr, nullptr);
      });
    });
  }

  // Samples that broke each constraint (a sample may break several): what a
  // robot standing still because every plan is infeasible tells its watchers.
  void count_violations() noexcept {
    trajectory.violated_samples.fill(0);
    for (int k = 0; k < samples; ++k) {
      const std::uint32_t v = violations[static_cast<std::size_t>(k)];
      for (int b = 0; b < kViolationKinds; ++b) trajectory.violated_samples[b] += (v >> b) & 1u;
    }
  }

  // Importance weights. Serial and in sample order, so the result does not
  // depend on the thread count. Returns the number of feasible samples.
  int weights(int& best) noexcept {
    float cmin = plan_detail::kInfCost;
    double sum = 0.0;
    int feasible = 0;
    best = -1;
    for (int k = 0; k < samples; ++k) {
      const float c = cost[k];
      if (!(c < plan_detail::kInfCost)) continue;  // infeasible (or NaN): weight 0
      ++feasible;
      sum += c;
      if (c < cmin) {
        cmin = c;
        best = k;
      }
    }
    if (feasible == 0) return 0;
    // Temperature relative to the spread of feasible costs: the objective's
    // scale changes by orders of magnitude with the distance to the goal.
    const double spread = sum / feasible - cmin;
    const double inv_scale = spread > 0.0 ? 1.0 / (params.temperature * spread) : 0.0;
    double wsum = 0.0;
    for (int k = 0; k < samples; ++k) {
      const float c = cost[k];
      const double w = c < plan_detail::kInfCost ? std::exp(-(c - cmin) * inv_scale) : 0.0;
      weight[k] = static_cast<float>(w);
      wsum += w;
    }
    const auto inv = static_cast<float>(1.0 / wsum);
    for (int k = 0; k < samples; ++k) weight[k] *= inv;
    return feasible;
  }

  // mean[t] = sum_k w_k u_k[t], over applied (limited) wheel speeds. Each step
  // is summed by one task in a fixed order.
  void update() noexcept {
    const int tasks = (steps + kStepsPerTask - 1) / kStepsPerTask;
    arena.execute([&] {
      tbb::parallel_for(
          tbb::blocked_range<int>(0, tasks, 1),
          [&](const tbb::blocked_range<int>& r) {
            for (int task = r.begin(); task < r.end(); ++task) {
              const int t_end = std::min(steps, (task + 1) * kStepsPerTask);
              for (int t = task * kStepsPerTask; t < t_end; ++t) {
                mean_left[t] = weighted_sum(applied_left.data() + std::size_t(t) * samples);
                mean_right[t] = weighted_sum(applied_right.data() + std::size_t(t) * samples);
              }
            }
          },
          tbb::simple_partitioner());
    });
  }

  float weighted_sum(const float* __restrict u) const noexcept {
    const float* __restrict w = weight.data();
    constexpr int kAcc = 16;
    float acc[kAcc] = {};
    for (int k = 0; k < samples; k += kAcc) {
      for (int j = 0; j < kAcc; ++j) acc[j] += w[k + j] * u[k + j];
    }
    float total = 0.0f;
    for (float a : acc) total += a;
    return total;
  }

  void copy_sample(int k) noexcept {
    for (int t = 0; t < steps; ++t) {
      mean_left[t] = applied_left[std::size_t(t) * samples + k];
      mean_right[t] = applied_right[std::size_t(t) * samples + k];
    }
  }

  // One MPPI iteration; false when every rollout was infeasible.
  bool iterate(KernelCycle in, float v_left0, float v_right0, int& feasible) noexcept {
    in.iteration = iteration++;
    rollouts(in);
    count_violations();
    int best = -1;
    feasible = weights(best);
    if (feasible == 0) return false;
    update();
    smoother.apply(mean_left.data(), v_left0);
    smoother.apply(mean_right.data(), v_right0);
    // The average of feasible rollouts can cut a corner: fall back to the best one.
    if (!run_one<false>(in, mean_left.data(), mean_right.data()).feasible()) copy_sample(best);
    return true;
  }

  // Cold start: the mean is the cheapest of "hold the current wheel speeds"
  // and the straight two-speed sequences "speed a until t_b, then speed b"
  // (a, b in 0, 1/4 .. 1 of the speed limit, t_b every second of the horizon;
  // the kernel applies the acceleration limit). From a standing mean the
  // sampled rollouts converge to plans that cost several percent more than
  // the best straight one (backing into unknown space behind the robot first:
  // docs/planner.md); the noise then only has to refine a good plan.
  void cold_start(const KernelCycle& in) noexcept {
    std::fill(mean_left.begin(), mean_left.end(), in.start.v_left);
    std::fill(mean_right.begin(), mean_right.end(), in.start.v_right);
    float best = run_one<false>(in, mean_left.data(), mean_right.data()).total;
    constexpr int kLevels = 5;
    const int knot = std::max(1, static_cast<int>(std::lround(params.rate_hz)));
    for (int a = 0; a < kLevels; ++a) {
      for (int b = 0; b < kLevels; ++b) {
        for (int switch_step = knot; switch_step < steps + (a == b ? 0 : knot);
             switch_step += a == b ? steps : knot) {
          const float va = kernel.max_wheel_mps * static_cast<float>(a) / (kLevels - 1);
          const float vb = kernel.max_wheel_mps * static_cast<float>(b) / (kLevels - 1);
          for (int t = 0; t < steps; ++t) seed[t] = t < switch_step ? va : vb;
          const float c = run_one<false>(in, seed.data(), seed.data()).total;
          if (c < best) {
            best = c;
            std::copy(seed.begin(), seed.end(), mean_left.begin());
            std::copy(seed.begin(), seed.end(), mean_right.begin());
          }
        }
      }
    }
  }

  void shift() noexcept {
    std::copy(mean_left.begin() + 1, mean_left.end(), mean_left.begin());
    std::copy(mean_right.begin() + 1, mean_right.end(), mean_right.begin());
  }

  // Fills the trajectory from the recorder (after run_one<true>).
  void fill(const VehicleState& st, const TerrainMap& terrain) noexcept {
    const float inv_track = 1.0f / track_eff_m;
    for (int i = 0; i <= steps; ++i) {
      TrajectoryPoint& p = trajectory.points[i];
      p.t_s = static_cast<float>(i) * dt_s;
      p.x_m = st.x_m + rec_x[i];
      p.y_m = st.y_m + rec_y[i];
      p.yaw_rad = wrap_pi(rec_yaw[i]);
      p.v_left_mps = rec_vl[i];
      p.v_right_mps = rec_vr[i];
      p.v_mps = 0.5f * (rec_vl[i] + rec_vr[i]);
      p.omega_radps = (rec_vr[i] - rec_vl[i]) * inv_track;
      p.cell = CellState::kUnknown;
      p.slope_rad = NAN;
      const double fc = std::floor((p.x_m - terrain.origin_x_m) / terrain.resolution_m);
      const double fr = std::floor((p.y_m - terrain.origin_y_m) / terrain.resolution_m);
      if (fc >= 0.0 && fr >= 0.0 && fc < terrain.width && fr < terrain.height) {
        const std::size_t idx = terrain.index(static_cast<int>(fc), static_cast<int>(fr));
        if (idx < terrain.state.size()) p.cell = terrain.state[idx];
        if (idx < terrain.slope_rad.size()) p.slope_rad = terrain.slope_rad[idx];
      }
    }
  }

  bool finite_trajectory() const noexcept {
    for (const auto& p : trajectory.points) {
      if (!std::isfinite(p.x_m) || !std::isfinite(p.y_m) || !std::isfinite(p.v_left_mps) ||
          !std::isfinite(p.v_right_mps) || !std::isfinite(p.yaw_rad)) {
        return false;
      }
    }
    return true;
  }

  // Bad input: no map or state to simulate in. Ramp the wheels down from the
  // current speeds where they are finite, and stay where we are.
  void blind_stop(const VehicleState& st) noexcept {
    const float dv = static_cast<float>(vehicle.brake_decel_mps2()) * dt_s;
    float vl = std::isfinite(st.v_left_mps) ? static_cast<float>(st.v_left_mps) : 0.0f;
    float vr = std::isfinite(st.v_right_mps) ? static_cast<float>(st.v_right_mps) : 0.0f;
    const double x = std::isfinite(st.x_m) ? st.x_m : 0.0;
    const double y = std::isfinite(st.y_m) ? st.y_m : 0.0;
    const float yaw = std::isfinite(st.yaw_rad) ? wrap_pi(static_cast<float>(st.yaw_rad)) : 0.0f;
    for (int i = 0; i <= steps; ++i) {
      TrajectoryPoint& p = trajectory.points[i];
      p = TrajectoryPoint{};
      p.t_s = static_cast<float>(i) * dt_s;
      p.x_m = x;
      p.y_m = y;
      p.yaw_rad = yaw;
      p.v_left_mps = vl;
      p.v_right_mps = vr;
      p.v_mps = 0.5f * (vl + vr);
      p.omega_radps = (vr - vl) / track_eff_m;
      vl = std::clamp(0.0f, vl - dv, vl + dv);
      vr = std::clamp(0.0f, vr - dv, vr + dv);
    }
    trajectory.cost = plan_detail::kInfCost;
    trajectory.reaches_goal = false;
    trajectory.time_to_reach_s = 0.0f;
    std::fill(mean_left.begin(), mean_left.end(), 0.0f);
    std::fill(mean_right.begin(), mean_right.end(), 0.0f);
  }

  PlanStatus plan(const TerrainMap& terrain, const VehicleState& st,
                  const GoalPoint& goal) noexcept {
    trajectory.feasible_samples = 0;
    if (!finite_state(st) || !std::isfinite(goal.x_m) || !std::isfinite(goal.y_m) ||
        !build_map(terrain)) {
      blind_stop(st);
      warm = false;
      return trajectory.status = PlanStatus::kBadInput;
    }
    const KernelCycle in = cycle(st, goal);
    if (warm) {
      shift();
    } else {
      cold_start(in);
    }
    bool any = false;
    int feasible = 0;
    for (int it = 0; it < params.iterations; ++it) {
      any = iterate(in, in.start.v_left, in.start.v_right, feasible);
    }
    trajectory.feasible_samples = feasible;
    PlanStatus status = PlanStatus::kOk;
    if (!any) {
      // Controlled stop: the kernel turns a zero target into braking at the limit.
      std::fill(mean_left.begin(), mean_left.end(), 0.0f);
      std::fill(mean_right.begin(), mean_right.end(), 0.0f);
      status = PlanStatus::kAllInfeasible;
    }
    const RolloutCost c = run_one<true>(in, mean_left.data(), mean_right.data());
    fill(st, terrain);
    if (!finite_trajectory()) {
      blind_stop(st);
      warm = false;
      return trajectory.status = PlanStatus::kBadInput;
    }
    trajectory.cost = c.total;
    trajectory.reaches_goal = c.reaches_goal;
    trajectory.time_to_reach_s = c.time_to_reach_s;
    warm = true;
    return trajectory.status = status;
  }
};

Planner::Planner(const PlannerParams& planner, const VehicleParams& vehicle, const RiskParams& risk)
    : impl_(std::make_unique<Impl>(planner, vehicle, risk)) {}

Planner::~Planner() = default;

void Planner::reserve_map(int width, int height) { impl_->map.reserve(width, height); }

PlanStatus Planner::plan(const TerrainMap& map, const VehicleState& state,
                         const GoalPoint& goal) noexcept {
  return impl_->plan(map, state, goal);
}

const Trajectory& Planner::trajectory() const noexcept { return impl_->trajectory; }

float Planner::command_left_mps() const noexcept { return impl_->trajectory.points[1].v_left_mps; }

float Planner::command_right_mps() const noexcept {
  return impl_->trajectory.points[1].v_right_mps;
}

void Planner::reset() noexcept { impl_->warm = false; }

RolloutCost Planner::evaluate(const TerrainMap& map, const VehicleState& state,
                              const GoalPoint& goal, const float* v_left_mps,
                              const float* v_right_mps) noexcept {
  RolloutCost out;
  // Bad input is not a blocked rollout: say so, and cost nothing.
  if (!finite_state(state) || !std::isfinite(goal.x_m) || !std::isfinite(goal.y_m) ||
      v_left_mps == nullptr || v_right_mps == nullptr || !impl_->build_map(map)) {
    out.status = PlanStatus::kBadInput;
    out.total = plan_detail::kInfCost;
    return out;
  }
  return impl_->run_one<false>(impl_->cycle(state, goal), v_left_mps, v_right_mps);
}

int Planner::steps() const noexcept { return impl_->steps; }
int Planner::samples() const noexcept { return impl_->samples; }
std::int64_t Planner::sample_steps() const noexcept {
  return static_cast<std::int64_t>(impl_->steps) * impl_->samples;
}

tbb::task_arena& Planner::arena() noexcept { return impl_->arena; }

int Planner::rollout_points(int step_stride) const noexcept {
  return step_stride < 1 ? 0 : impl_->steps / step_stride + 1;
}

// The kernel's motion model (midpoint heading rule) with exact sin / cos:
// for viewing, not costing, so the few ulps from its Taylor series do not matter.
std::size_t Planner::copy_rollouts(std::span<RolloutPoint> out, int count,
                                   int step_stride) const noexcept {
  const Impl& m = *impl_;
  const int per = rollout_points(step_stride);
  if (per == 0 || count < 1 || m.iteration == 0 || m.trajectory.status == PlanStatus::kBadInput) {
    return 0;
  }
  count =
      std::min({count, m.samples, static_cast<int>(out.size() / static_cast<std::size_t>(per))});
  const TrajectoryPoint& p0 = m.trajectory.points[0];
  const float half_dt = 0.5f * m.dt_s, inv_track = 1.0f / m.track_eff_m;
  std::size_t n = 0;
  for (int r = 0; r < count; ++r) {
    const int k = static_cast<int>(static_cast<std::int64_t>(r) * m.samples / count);
    double x = p0.x_m, y = p0.y_m, yaw = p0.yaw_rad;
    const float c = m.cost[static_cast<std::size_t>(k)];
    out[n++] = {static_cast<float>(x), static_cast<float>(y), c, static_cast<std::uint32_t>(k)};
    for (int t = 0; t < m.steps; ++t) {
      const std::size_t i = static_cast<std::size_t>(t) * m.samples + k;
      const float vl = m.applied_left[i], vr = m.applied_right[i];
      const double v = 0.5 * (vl + vr), w = (vr - vl) * inv_track;
      x += v * m.dt_s * std::cos(yaw + w * half_dt);
      y += v * m.dt_s * std::sin(yaw + w * half_dt);
      yaw += w * m.dt_s;
      if ((t + 1) % step_stride == 0) {
        out[n++] = {static_cast<float>(x), static_cast<float>(y), c, static_cast<std::uint32_t>(k)};
      }
    }
  }
  return n;
}

}  // namespace ramp::core
