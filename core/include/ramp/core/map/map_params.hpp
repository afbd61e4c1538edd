// Mapping parameters (section II of the paper). Visited by the config loader.
#pragma once

#include "ramp/core/param_schema.hpp"

namespace ramp::core {

enum class MapMethod { kInflation, kRaytrace };
inline constexpr ChoiceNames<MapMethod, 2> kMapMethodNames{
    {{"inflation", MapMethod::kInflation}, {"raytrace", MapMethod::kRaytrace}}};

struct GroundClassifierParams {
  // 35 deg: the paper's hill is 30 deg and must stay ground (its slope is what the risk
  // constraints need); lambda1 = 45 deg is where the planner refuses it.
  double max_ground_slope_deg = 35.0;   // steepest terrain still called ground
  double max_step_height_m = 0.15;      // local jump above neighbours that breaks ground
  double obstacle_min_height_m = 0.25;  // above local ground: below this is not an obstacle
  double obstacle_max_height_m = 2.0;   // above this (overhangs, branches) it does not matter
  double cell_size_m = 0.5;             // classifier grid (coarser than the map: sparse scans)
  double flat_slope_deg = 15.0;         // steeper only where the cell is on a genuine slope
  double island_slope_deg = 5.0;  // ground rise assumed across unseen space to a ground island

  template <class V>
  void visit(V& v) {
    v.value("max_ground_slope_deg", max_ground_slope_deg, 1.0, 60.0, "deg",
            "steepest local terrain still classified ground");
    v.value("max_step_height_m", max_step_height_m, 0.01, 1.0, "m",
            "height jump over neighbouring ground that makes a point non-ground");
    v.value("obstacle_min_height_m", obstacle_min_height_m, 0.0, 2.0, "m",
            "obstacle band: lowest height above local ground that blocks the robot");
    v.value("obstacle_max_height_m", obstacle_max_height_m, 0.1, 10.0, "m",
            "obstacle band: highest height above local ground that matters");
    v.value("cell_size_m", cell_size_m, 0.1, 2.0, "m",
            "cell of the classifier's ground-height grid");
    v.value("flat_slope_deg", flat_slope_deg, 1.0, 60.0, "deg",
            "ground rising faster than this from visible ground needs slope neighbours above "
            "and below (an object top has none)");
    v.value("island_slope_deg", island_slope_deg, 0.0, 45.0, "deg",
            "a small patch of ground surrounded by unseen space is ground only within a step "
            "of the ground seen around it plus this slope across the gap (a rock top seen over "
            "a crest is not)");
  }
};

struct MapParams {
  MapMethod method = MapMethod::kInflation;  // set by the pipeline preset
  double size_m = 100.0;
  double resolution_m = 0.2;
  double inflation_radius_m = 0.4;
  double memory_window_s = 2.0;
  double raytrace_range_m = 40.0;
  double normal_radius_m = 0.6;
  int normal_min_cells = 6;            // fewer supported cells in the radius: no normal (NaN)
  double min_range_m = 1.0;            // self-hits of the robot and the sensor mount
  double start_ground_radius_m = 0.0;  // 0: off; else the ground the robot starts on is known
  int max_points = 262144;             // per update; preallocated, the rest is counted and dropped
  double deskew_step_s = 0.0005;       // poses are interpolated on this time grid
  int threads = 1;                     // 1: serial; >1: a TBB arena of this many threads
  double shadow_range_m = 0.0;         // 0: off; else the sensor's shadow out to this range
  double sensor_height_m = 0.0;  // the LiDAR's mount height (set from lidar.extrinsics, not a key)
  GroundClassifierParams ground;

  template <class V>
  void visit(V& v) {
    v.value("size_m", size_m, 10.0, 400.0, "m", "side of the square robot-centred map");
    v.value("resolution_m", resolution_m, 0.05, 1.0, "m", "cell size");
    v.value("inflation_radius_m", inflation_radius_m, 0.05, 3.0, "m",
            "radius of the known-free disc around each ground point");
    v.value("memory_window_s", memory_window_s, 0.0, 60.0, "s",
            "raw maps of the last t seconds are aggregated (persistent memory)");
    v.value("raytrace_range_m", raytrace_range_m, 1.0, 200.0, "m",
            "raytracing baseline: rays longer than this clear only this far");
    v.value("normal_radius_m", normal_radius_m, 0.1, 5.0, "m",
            "radius of the neighbourhood whose covariance gives the surface normal");
    v.value("normal_min_cells", normal_min_cells, 3, 200, "",
            "supported cells needed within normal_radius_m for a normal (else NaN)");
    v.value("min_range_m", min_range_m, 0.0, 10.0, "m",
            "returns closer to the sensor than this are dropped (self-hits)");
    v.value("start_ground_radius_m", start_ground_radius_m, 0.0, 10.0, "m",
            "at the first update (and after a clear) cells this close to the sensor that hold "
            "no return of it are known free: the ground the robot stands on, which the LiDAR's "
            "lowest beam cannot reach (0: off)");
    v.value("max_points", max_points, 1024, 4194304, "",
            "most points one update takes (buffers are sized for it at start)");
    v.value("deskew_step_s", deskew_step_s, 1e-5, 0.05, "s",
            "time grid on which the pose is interpolated for deskewing");
    v.value("threads", threads, 1, 64, "", "threads of the map update (1: serial, no TBB)");
    v.value("shadow_range_m", shadow_range_m, 0.0, 100.0, "m",
            "unknown cells within this range where an obstacle of obstacle_min_height_m "
            "would be out of the sensor's sight (behind a crest or an obstacle) are marked "
            "hidden for the planner (0: off)");
    v.section("ground", ground);
  }
};

}  // namespace ramp::core
