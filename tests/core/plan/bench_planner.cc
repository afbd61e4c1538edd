// Planner throughput: one plan() cycle with one MPPI iteration (noise,
// rollouts, RAMP cost with every risk constraint, weights, update, smoothing,
// plus packing the map and extracting the trajectory), 200 steps, on a 100 m
// map at 0.2 m with known, unknown, sloped and occupied terrain.
#include <benchmark/benchmark.h>

#include "bench_planner_map.hpp"
#include "ramp/core/plan/planner_map.hpp"

namespace {

using namespace ramp::core;
using bench::bench_map;
using bench::kBenchGoal;
using bench::kBenchStart;

void BM_PlannerIteration(benchmark::State& state) {
  PlannerParams p;
  p.samples = static_cast<int>(state.range(0));
  p.threads = static_cast<int>(state.range(1));
  p.iterations = 1;
  if (state.range(2) != 0) {  // config/sim.yaml's footprint: centre disc and four corner circles
    p.footprint_corner_x_m = 0.5;
    p.footprint_corner_y_m = 0.55;
    p.footprint_corner_radius_m = 0.4;
  }
  VehicleParams vehicle;
  if (state.range(3) != 0) {  // config/sim.yaml's braking limits (docs/planner.md "Braking")
    vehicle.max_wheel_decel_mps2 = 5.0;
    vehicle.max_downhill_decel_mps2 = 1.0;
  }
  Planner planner(p, vehicle, RiskParams{});
  const TerrainMap map = bench_map();
  const VehicleState start = kBenchStart;
  const GoalPoint goal = kBenchGoal;
  for (int i = 0; i < 3; ++i) planner.plan(map, start, goal);  // warm up, settle the mean
  for (auto _ : state) {
    benchmark::DoNotOptimize(planner.plan(map, start, goal));
  }
  state.counters["sample_steps_per_s"] = benchmark::Counter(
      static_cast<double>(planner.sample_steps()) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PlannerIteration)
    ->ArgNames({"K", "threads", "corners", "braking"})
    ->ArgsProduct({{1024, 4096, 8192, 16384}, {1, 2}, {0}, {0}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
// The corner circles' price: K = 8192, alternating with and without.
BENCHMARK(BM_PlannerIteration)
    ->Name("BM_PlannerIterationCorners")
    ->ArgNames({"K", "threads", "corners", "braking"})
    ->ArgsProduct({{8192}, {1, 2}, {0, 1}, {0}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
// The braking limits' price: K = 8192, alternating with and without.
BENCHMARK(BM_PlannerIteration)
    ->Name("BM_PlannerIterationBraking")
    ->ArgNames({"K", "threads", "corners", "braking"})
    ->ArgsProduct({{8192}, {1, 2}, {0}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
// The same with the CPU time of the whole process (all planner threads): on a
// box shared with other jobs, wall time includes preemption, this does not.
BENCHMARK(BM_PlannerIteration)
    ->Name("BM_PlannerIterationProcessCpu")
    ->ArgNames({"K", "threads", "corners", "braking"})
    ->ArgsProduct({{8192}, {1, 2}, {0}, {0}})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

// A cold plan() (first cycle, or after reset()): the cold start is evaluated
// before the iteration. K = 8192, 1 iteration, 1 thread.
void BM_PlannerColdStart(benchmark::State& state) {
  PlannerParams p;
  p.samples = 8192;
  p.threads = 1;
  p.iterations = 1;
  // No arguments (state.range() would read past them): the default vehicle.
  Planner planner(p, VehicleParams{}, RiskParams{});
  const TerrainMap map = bench_map();
  const VehicleState start{50.0, 50.0, 0.2, 0.0, 0.0};
  const GoalPoint goal = kBenchGoal;
  planner.plan(map, start, goal);
  for (auto _ : state) {
    planner.reset();
    benchmark::DoNotOptimize(planner.plan(map, start, goal));
  }
}
BENCHMARK(BM_PlannerColdStart)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PlannerMapPack(benchmark::State& state) {
  const TerrainMap map = bench_map();
  PlannerMap packed;
  for (auto _ : state) {
    benchmark::DoNotOptimize(packed.build(map, PlannerParams{}, RiskParams{}));
  }
}
BENCHMARK(BM_PlannerMapPack)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
