// Map update on the labelled real frames: the inflation pipeline against the
// raytracing baseline in the same run, 1 and 2 threads, plus the classifier's
// ground figures as counters. Skips a frame whose shared file is absent.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>
#include <vector>

#include "ramp/core/map/ground_score.hpp"
#include "ramp/core/map/rolling_terrain_map.hpp"
#include "scan_files.hpp"

namespace {

using namespace ramp;

struct Frame {
  std::vector<core::LidarPoint> points;
  std::vector<std::uint32_t> labels;
};

const Frame* frame(int index) {
  static std::vector<Frame> frames = [] {
    std::vector<Frame> out(4);
    for (int i = 0; i < 4; ++i) {
      const std::string base = std::string(RAMP_SHARED_DIR) + "/" + test::kGroundFrames[i];
      if (!std::filesystem::exists(base + ".bin")) continue;
      out[i].points = test::read_kitti_bin(base + ".bin");
      out[i].labels = test::read_labels(base + ".label");
    }
    return out;
  }();
  return frames[index].points.empty() ? nullptr : &frames[index];
}

// Args: frame index (0: SemanticKITTI 000000, 3: RELLIS-3D), method, threads,
// shadow range (0: off; 25: config/sim.yaml's, docs/mapping.md "The sensor's shadow").
void BM_MapUpdate(benchmark::State& state) {
  const Frame* f = frame(static_cast<int>(state.range(0)));
  if (!f) {
    state.SkipWithError("shared data/ground absent");
    return;
  }
  core::MapParams p;
  p.method = state.range(1) ? core::MapMethod::kRaytrace : core::MapMethod::kInflation;
  p.threads = static_cast<int>(state.range(2));
  p.shadow_range_m = static_cast<double>(state.range(3));
  p.sensor_height_m = 1.7;
  core::RollingTerrainMap map(p);
  core::StampedPose pose;
  double t = 0.0;
  for (auto _ : state) {
    pose.stamp_s = t;
    const core::ScanSlice slice{f->points.data(), f->points.size(), t};
    benchmark::DoNotOptimize(map.update(slice, {&pose, 1}));
    t += 0.1;
  }
  state.counters["points"] = static_cast<double>(f->points.size());
  state.SetLabel(std::string(state.range(1) ? "raytrace" : "inflation") + " " +
                 (state.range(0) == 3 ? "rellis3d" : "semantickitti"));
}
BENCHMARK(BM_MapUpdate)
    ->ArgNames({"frame", "raytrace", "threads", "shadow"})
    ->ArgsProduct({{0, 3}, {0, 1}, {1, 2}, {0}})
    ->Args({0, 0, 1, 25})
    ->Args({3, 0, 1, 25})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_Export(benchmark::State& state) {
  core::MapParams p;
  core::RollingTerrainMap map(p);
  core::TerrainMap out;
  map.prepare(out);
  for (auto _ : state) benchmark::DoNotOptimize(map.export_to(out));
}
BENCHMARK(BM_Export)->Unit(benchmark::kMicrosecond);

// One update per frame; the ground figures (percent) as counters.
void BM_GroundQuality(benchmark::State& state) {
  const int i = static_cast<int>(state.range(0));
  const Frame* f = frame(i);
  if (!f) {
    state.SkipWithError("shared data/ground absent");
    return;
  }
  core::MapParams p;
  core::RollingTerrainMap map(p);
  core::StampedPose pose;
  core::GroundScore s;
  for (auto _ : state) {
    const core::ScanSlice slice{f->points.data(), f->points.size(), 0.0};
    benchmark::DoNotOptimize(map.update(slice, {&pose, 1}));
    s = core::score_ground(f->points, f->labels, map.last_points().cls,
                           core::guess_label_set(f->labels));
  }
  state.counters["precision"] = s.precision();
  state.counters["recall"] = s.recall();
  state.counters["f1"] = s.f1();
  state.SetLabel(test::kGroundFrames[i]);
}
BENCHMARK(BM_GroundQuality)->DenseRange(0, 3)->Iterations(3)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
