// The rollout kernel against the ideal fused kernel (ideal_kernel.hpp), in
// the same process and on the same inputs: K = 8192 samples x 200 steps on
// bench_map(), the mean sequence of a settled planner, 1 or 2 TBB threads.
// The ratio real / ideal is taken between BM_RolloutKernel and
// BM_IdealKernel of one run; BM_PeakFma and BM_PeakTriad give the machine's
// compute and memory ceilings for the roofline (docs/results/benchmarks.md).
#include <benchmark/benchmark.h>
#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/partitioner.h>
#include <oneapi/tbb/task_arena.h>

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_planner_map.hpp"
#include "ideal_kernel.hpp"
#include "kernel/batch.hpp"
#include "kernel/kernel_rules.hpp"
#include "kernel/kernel_setup.hpp"
#include "ramp/core/plan/planner_map.hpp"

namespace {

using namespace ramp::core;
namespace pd = ramp::core::plan_detail;

// The kernel's inputs as Planner builds them for one cycle on bench_map(),
// with the mean sequence a planner settled on after three cycles.
struct KernelBench {
  PlannerParams params;
  VehicleParams vehicle;
  RiskParams risk;
  pd::KernelSizes sizes = pd::kernel_sizes(params, vehicle, pd::kLanes);
  pd::KernelConfig cfg = pd::make_kernel_config(params, vehicle, risk, sizes);
  PlannerMap map;
  std::vector<float> mean_left, mean_right;
  std::vector<float> cost, applied_left, applied_right;
  std::vector<std::uint32_t> violations;
  pd::KernelCycle cyc;

  KernelBench() {
    const TerrainMap terrain = bench::bench_map();
    Planner planner(params, vehicle, risk);
    for (int i = 0; i < 3; ++i) planner.plan(terrain, bench::kBenchStart, bench::kBenchGoal);
    for (int t = 0; t < sizes.steps; ++t) {
      mean_left.push_back(planner.trajectory().points[t + 1].v_left_mps);
      mean_right.push_back(planner.trajectory().points[t + 1].v_right_mps);
    }
    const auto samples = static_cast<std::size_t>(sizes.samples);
    cost.assign(samples, 0.0f);
    violations.assign(samples, 0u);
    applied_left.assign(samples * static_cast<std::size_t>(sizes.steps), 0.0f);
    applied_right.assign(applied_left.size(), 0.0f);
    if (!map.build(terrain, params, risk)) throw std::runtime_error("bench_kernel: map");
    cyc = pd::make_kernel_cycle(params, risk, map, bench::kBenchStart, bench::kBenchGoal,
                                mean_left.data(), mean_right.data());
  }

  double sample_steps() const { return static_cast<double>(sizes.samples) * sizes.steps; }
};

KernelBench& kernel_bench() {
  static KernelBench b;
  return b;
}

void report(benchmark::State& state, double per_iteration, const char* name) {
  state.counters[name] = benchmark::Counter(per_iteration * static_cast<double>(state.iterations()),
                                            benchmark::Counter::kIsRate);
}

// The planner's rollouts: every stage, the instance Planner picks for these inputs.
void BM_RolloutKernel(benchmark::State& state) {
  KernelBench& b = kernel_bench();
  tbb::task_arena arena(static_cast<int>(state.range(0)));
  const pd::Block block =
      pd::pick_block<pd::kLanes, true, true>(b.params.cost, pd::kernel_rules(b.cfg, b.cyc));
  for (auto _ : state) {
    arena.execute([&] {
      pd::for_each_block(b.sizes.samples, [&](int k0) {
        block(b.cfg, b.cyc, k0, b.cost.data() + k0, b.applied_left.data(), b.applied_right.data(),
              b.violations.data(), nullptr, nullptr);
      });
    });
    benchmark::DoNotOptimize(b.cost.data());
    benchmark::ClobberMemory();
  }
  report(state, b.sample_steps(), "sample_steps_per_s");
}

// The ideal fused kernel on the same inputs.
void BM_IdealKernel(benchmark::State& state) {
  KernelBench& b = kernel_bench();
  tbb::task_arena arena(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    arena.execute([&] {
      pd::for_each_block(b.sizes.samples, [&](int k0) {
        bench::ideal_block<pd::kLanes>(b.cfg, b.cyc, k0, b.cost.data() + k0, b.applied_left.data(),
                                       b.applied_right.data());
      });
    });
    benchmark::DoNotOptimize(b.cost.data());
    benchmark::ClobberMemory();
  }
  report(state, b.sample_steps(), "sample_steps_per_s");
}

// The compute ceiling: independent 16-float fused multiply-adds, enough of
// them to hide the FMA latency, on each thread of the arena.
using Vec16 = float __attribute__((vector_size(64)));
constexpr int kFmaChains = 12;
constexpr int kFmaRounds = 1 << 20;

float fma_chains(float seed) {
  Vec16 acc[kFmaChains];
  for (int j = 0; j < kFmaChains; ++j) acc[j] = Vec16{} + seed + static_cast<float>(j);
  const Vec16 a = Vec16{} + 0.999999f, c = Vec16{} + 1e-7f;
  for (int n = 0; n < kFmaRounds; ++n) {
    for (int j = 0; j < kFmaChains; ++j) acc[j] = acc[j] * a + c;
  }
  float total = 0.0f;
  for (int j = 0; j < kFmaChains; ++j) {
    for (int l = 0; l < 16; ++l) total += acc[j][l];
  }
  return total;
}

void BM_PeakFma(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  tbb::task_arena arena(threads);
  std::vector<float> out(static_cast<std::size_t>(threads));
  for (auto _ : state) {
    arena.execute([&] {
      tbb::parallel_for(
          tbb::blocked_range<int>(0, threads, 1),
          [&](const tbb::blocked_range<int>& r) {
            for (int t = r.begin(); t < r.end(); ++t) out[t] = fma_chains(static_cast<float>(t));
          },
          tbb::simple_partitioner());
    });
    benchmark::DoNotOptimize(out.data());
  }
  report(state, 2.0 * 16.0 * kFmaChains * kFmaRounds * threads, "flops_per_s");
}

// The memory ceiling: STREAM's triad a = b + s c over arrays far larger than
// the caches (12 bytes a float moved, as STREAM counts it).
void BM_PeakTriad(benchmark::State& state) {
  constexpr std::size_t kFloats = std::size_t{1} << 24;  // 64 MiB an array
  tbb::task_arena arena(static_cast<int>(state.range(0)));
  std::vector<float> a(kFloats, 0.0f), bv(kFloats, 1.0f), c(kFloats, 2.0f);
  for (auto _ : state) {
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, kFloats, kFloats / 64),
                        [&](const tbb::blocked_range<std::size_t>& r) {
                          for (std::size_t i = r.begin(); i < r.end(); ++i) {
                            a[i] = bv[i] + 3.0f * c[i];
                          }
                        });
    });
    benchmark::DoNotOptimize(a.data());
    benchmark::ClobberMemory();
  }
  report(state, 12.0 * static_cast<double>(kFloats), "bytes_per_s");
}

// Each on 1 and 2 threads, in wall time and in the process CPU time of all
// threads (rates then per CPU second): on a shared machine wall time includes
// preemption by other jobs, CPU time does not.
void register_both(const char* name, void (*fn)(benchmark::State&)) {
  benchmark::RegisterBenchmark(name, fn)
      ->ArgName("threads")
      ->Arg(1)
      ->Arg(2)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark((std::string(name) + "ProcessCpu").c_str(), fn)
      ->ArgName("threads")
      ->Arg(1)
      ->Arg(2)
      ->Unit(benchmark::kMillisecond)
      ->MeasureProcessCPUTime();
}

const bool kRegistered = [] {
  register_both("BM_RolloutKernel", BM_RolloutKernel);
  register_both("BM_IdealKernel", BM_IdealKernel);
  register_both("BM_PeakFma", BM_PeakFma);
  register_both("BM_PeakTriad", BM_PeakTriad);
  return true;
}();

}  // namespace
