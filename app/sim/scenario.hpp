// A bench scenario: terrain, obstacles, start, goal, physics, sensor and the
// outcome thresholds, one YAML file in config/scenarios/. Described once by
// visit() (the schema protocol of core/param_schema.hpp) and read with the
// same walker as the robot configs, so a new scenario needs no code.
// World frame: REP-103, x along the run-up towards the hill, z up, origin at
// the start of the run-up on the ground.
#pragma once

#include <string>

#include "ramp/core/param_schema.hpp"

namespace ramp::sim {

enum class Platform { kWarthog, kHusky };
inline constexpr core::ChoiceNames<Platform, 2> kPlatformNames{
    {{"warthog", Platform::kWarthog}, {"husky", Platform::kHusky}}};

enum class ObstacleShape { kSphere, kCylinder, kBox };
inline constexpr core::ChoiceNames<ObstacleShape, 3> kObstacleShapeNames{
    {{"sphere", ObstacleShape::kSphere},
     {"cylinder", ObstacleShape::kCylinder},
     {"box", ObstacleShape::kBox}}};

enum class SimLidarModel { kVlp16, kVlp32c };
inline constexpr core::ChoiceNames<SimLidarModel, 2> kSimLidarModelNames{
    {{"vlp16", SimLidarModel::kVlp16}, {"vlp32c", SimLidarModel::kVlp32c}}};

// What the ground is (terrain.kind). Every kind but saddle adds its relief
// to the profile hill below (hill_height_m 0: none), so a family can sample
// any kind with or without a hill: app/sim/terrain_*.hpp say how each is made.
enum class TerrainKind { kProfile, kSideSlope, kDitch, kSaddle, kRough, kScan };
inline constexpr core::ChoiceNames<TerrainKind, 6> kTerrainKindNames{
    {{"profile", TerrainKind::kProfile},
     {"side_slope", TerrainKind::kSideSlope},
     {"ditch", TerrainKind::kDitch},
     {"saddle", TerrainKind::kSaddle},
     {"rough", TerrainKind::kRough},
     {"scan", TerrainKind::kScan}}};

// Flat run-up, a straight slope, a plateau, flat ground beyond (x), or a
// heightmap file (rows of heights in metres, row 0 at the lowest y); the
// kind's relief on top. The grid spans x from -10 m to terrain_end_x_m().
struct TerrainParams {
  TerrainKind kind = TerrainKind::kProfile;
  double runup_m = 15.0;
  double slope_deg = 30.0;
  double hill_height_m = 6.0;
  double plateau_m = 30.0;
  double beyond_m = 15.0;      // flat ground past the plateau (structures stand there)
  double width_m = 50.0;       // y extent, centred on y = 0
  double resolution_m = 0.25;  // heightfield cell
  double edge_round_m = 1.0;   // the foot and the crest are rounded over this length
  std::string heightmap_file;  // non-empty: heights from this file instead
  double friction = 1.0;       // Coulomb, ground against wheels
  // side_slope: the ground rises along +y (the route, along x, traverses it).
  double cross_slope_deg = 15.0;
  // ditch: a trench across the route, flat-bottomed, centred on ditch_x_m.
  double ditch_x_m = 20.0;
  double ditch_depth_m = 0.5;
  double ditch_width_m = 1.5;  // the flat bottom
  double ditch_wall_deg = 20.0;
  // saddle: the hill a ridge (up, plateau_m, down) with a pass at the route.
  double saddle_gap_m = 6.0;   // the pass's floor across y
  double saddle_drop_m = 2.0;  // the pass below the hills either side
  // rough: seeded value noise, |noise| <= rough_amplitude_m.
  double rough_amplitude_m = 0.15;
  double rough_wavelength_min_m = 2.0;
  double rough_wavelength_max_m = 8.0;
  int rough_octaves = 3;
  // scan: a real labelled LiDAR frame's ground (KITTI layout).
  std::string scan_file;
  std::string scan_label_file;
  std::string scan_ground_classes =
      "1 3 10 23 31 33";  // RELLIS-3D dirt grass asphalt concrete puddle mud
  double scan_x_m = 0.0;
  double scan_max_range_m = 40.0;
  double scan_smooth_m = 0.5;

  template <class V>
  void visit(V& v) {
    v.choice("kind", kind, kTerrainKindNames,
             "ground: the profile alone, or a side slope, ditch, saddle, rough ground or real "
             "scan (added to the profile; saddle replaces it)");
    v.value("runup_m", runup_m, 0.0, 500.0, "m", "flat ground from the start to the foot");
    v.value("slope_deg", slope_deg, 0.0, 45.0, "deg", "hill slope");
    v.value("hill_height_m", hill_height_m, 0.0, 50.0, "m", "height of the plateau");
    v.value("plateau_m", plateau_m, 1.0, 500.0, "m", "length of the hilltop plateau");
    v.value("beyond_m", beyond_m, 0.0, 200.0, "m", "flat ground past the plateau");
    v.value("width_m", width_m, 5.0, 500.0, "m", "terrain width (y), centred on y = 0");
    v.value("resolution_m", resolution_m, 0.05, 2.0, "m", "heightfield cell size");
    v.value("edge_round_m", edge_round_m, 0.0, 10.0, "m",
            "foot and crest rounded over this length (a real hill has no kink)");
    v.text("heightmap_file", heightmap_file,
           "heights file (rows of metres, row 0 lowest y, x from 0); empty: the profile above");
    v.value("friction", friction, 0.05, 3.0, "", "wheel-ground Coulomb friction");
    v.value("cross_slope_deg", cross_slope_deg, 0.0, 40.0, "deg",
            "side_slope: ground rising along +y, 0 at y = 0 (the route along x is a traverse)");
    v.value("ditch_x_m", ditch_x_m, 0.0, 1000.0, "m",
            "ditch: world x of the ditch's centre line (the ditch runs along y)");
    v.value("ditch_depth_m", ditch_depth_m, 0.0, 5.0, "m", "ditch: depth below the ground");
    v.value("ditch_width_m", ditch_width_m, 0.0, 50.0, "m", "ditch: width of the flat bottom");
    v.value("ditch_wall_deg", ditch_wall_deg, 1.0, 60.0, "deg",
            "ditch: wall slope (rims and corners rounded over edge_round_m)");
    v.value("saddle_gap_m", saddle_gap_m, 0.0, 200.0, "m",
            "saddle: width (y) of the pass's floor, centred on the route");
    v.value("saddle_drop_m", saddle_drop_m, 0.0, 50.0, "m",
            "saddle: the pass lies this far below the hills of hill_height_m either side");
    v.value("rough_amplitude_m", rough_amplitude_m, 0.0, 2.0, "m",
            "rough: noise bound, |noise| <= this (seeded from the trial seed)");
    v.value("rough_wavelength_min_m", rough_wavelength_min_m, 0.1, 200.0, "m",
            "rough: shortest wavelength (at least 2 x resolution_m)");
    v.value("rough_wavelength_max_m", rough_wavelength_max_m, 0.1, 200.0, "m",
            "rough: longest wavelength");
    v.value("rough_octaves", rough_octaves, 1, 8, "",
            "rough: wavelengths, geometric from max to min, amplitude with wavelength");
    v.text("scan_file", scan_file,
           "scan: KITTI .bin (float32 x y z intensity), relative to the repository root");
    v.text("scan_label_file", scan_label_file,
           "scan: its .label (uint32 a point, label & 0xFFFF the class)");
    v.text("scan_ground_classes", scan_ground_classes,
           "scan: ground class ids, spaces or commas (default RELLIS-3D's ground)");
    v.value("scan_x_m", scan_x_m, -500.0, 500.0, "m",
            "scan: world x of the sensor (at y = 0, its x forward along world x)");
    v.value("scan_max_range_m", scan_max_range_m, 1.0, 200.0, "m",
            "scan: ground points beyond this horizontal range dropped (too sparse)");
    v.value("scan_smooth_m", scan_smooth_m, 0.0, 5.0, "m",
            "scan: box smoothing half width (two passes); 0: none");
  }
};

// Obstacles placed from the trial seed in a region measured from the
// terrain's feature x (feature_x_m(): the crest, the plateau's near edge,
// for most kinds), where the LiDAR on the slope cannot see them.
struct RockParams {
  int count = 10;
  ObstacleShape shape = ObstacleShape::kSphere;
  double size_min_m = 0.6;  // radius (sphere, cylinder) or half side (box)
  double size_max_m = 0.9;
  double height_m = 0.0;  // cylinder / box height; 0: twice the size
  double from_crest_m = 4.0;
  double to_crest_m = 22.0;
  double half_width_m = 8.0;  // |y| at most
  double min_gap_m = 1.6;     // between obstacle surfaces (the robot may pass some)
  double goal_clearance_m = 3.0;

  template <class V>
  void visit(V& v) {
    v.value("count", count, 0, 200, "", "obstacles per trial");
    v.choice("shape", shape, kObstacleShapeNames, "rock shape (cones: cylinder)");
    v.value("size_min_m", size_min_m, 0.05, 5.0, "m", "smallest radius / half side");
    v.value("size_max_m", size_max_m, 0.05, 5.0, "m", "largest radius / half side");
    v.value("height_m", height_m, 0.0, 10.0, "m", "cylinder/box height; 0: twice the size");
    v.value("from_crest_m", from_crest_m, 0.0, 500.0, "m",
            "region start past the crest (the terrain's feature x, see feature_x_m)");
    v.value("to_crest_m", to_crest_m, 0.0, 500.0, "m", "region end past the crest (feature x)");
    v.value("half_width_m", half_width_m, 0.0, 250.0, "m", "region half width (|y|)");
    v.value("min_gap_m", min_gap_m, 0.0, 20.0, "m", "smallest gap between obstacles");
    v.value("goal_clearance_m", goal_clearance_m, 0.0, 50.0, "m",
            "no obstacle this close to the goal");
  }
};

// Tall boxes in a row past the plateau, seen from the foot of the hill (so a
// raytracing map clears the plateau, the paper's Fig. 2).
struct StructureParams {
  int count = 5;
  double height_m = 8.0;
  double side_m = 2.0;
  double spacing_m = 8.0;  // along y
  double past_plateau_m = 3.0;

  template <class V>
  void visit(V& v) {
    v.value("count", count, 0, 50, "", "structures in the row");
    v.value("height_m", height_m, 0.5, 50.0, "m", "structure height");
    v.value("side_m", side_m, 0.1, 20.0, "m", "structure footprint side");
    v.value("spacing_m", spacing_m, 0.5, 100.0, "m", "centre spacing along y");
    v.value("past_plateau_m", past_plateau_m, 0.0, 200.0, "m", "distance past the plateau end");
  }
};

struct PoseParams {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_deg = 0.0;
  template <class V>
  void visit(V& v) {
    v.value("x_m", x_m, -1e4, 1e4, "m", "world x");
    v.value("y_m", y_m, -1e4, 1e4, "m", "world y");
    v.value("yaw_deg", yaw_deg, -180.0, 180.0, "deg", "heading (0: +x, up the hill)");
  }
};

struct GoalParams {
  double x_m = 50.0;
  double y_m = 0.0;
  double radius_m = 2.0;
  template <class V>
  void visit(V& v) {
    v.value("x_m", x_m, -1e4, 1e4, "m", "world x of the goal");
    v.value("y_m", y_m, -1e4, 1e4, "m", "world y of the goal");
    v.value("radius_m", radius_m, 0.1, 50.0, "m", "reached within this distance");
  }
};

struct SimLidarParams {
  SimLidarModel model = SimLidarModel::kVlp16;
  double rate_hz = 10.0;
  double max_range_m = 100.0;
  double range_noise_m = 0.01;  // std of the range, per return
  double x_m = 0.3, y_m = 0.0, z_m = 0.85;
  double roll_deg = 0.0, pitch_deg = 0.0, yaw_deg = 0.0;
  template <class V>
  void visit(V& v) {
    v.choice("model", model, kSimLidarModelNames,
             "simulated sensor (the robot decoder is set to it)");
    v.value("rate_hz", rate_hz, 5.0, 20.0, "Hz", "rotation rate");
    v.value("max_range_m", max_range_m, 1.0, 200.0, "m", "no return beyond");
    v.value("range_noise_m", range_noise_m, 0.0, 1.0, "m", "range noise std");
    v.value("x_m", x_m, -5.0, 5.0, "m", "mount in base_link");
    v.value("y_m", y_m, -5.0, 5.0, "m", "mount in base_link");
    v.value("z_m", z_m, -5.0, 5.0, "m", "mount in base_link");
    v.value("roll_deg", roll_deg, -180.0, 180.0, "deg", "mount roll");
    v.value("pitch_deg", pitch_deg, -90.0, 90.0, "deg", "mount pitch");
    v.value("yaw_deg", yaw_deg, -180.0, 180.0, "deg", "mount yaw");
  }
};

struct OdometryParams {
  double rate_hz = 50.0;
  double latency_s = 0.01;
  double position_noise_m = 0.0;  // white, per sample
  double yaw_noise_deg = 0.0;
  template <class V>
  void visit(V& v) {
    v.value("rate_hz", rate_hz, 1.0, 1000.0, "Hz", "odometry samples");
    v.value("latency_s", latency_s, 0.0, 1.0, "s", "delivered this long after the sample time");
    v.value("position_noise_m", position_noise_m, 0.0, 1.0, "m", "position noise std");
    v.value("yaw_noise_deg", yaw_noise_deg, 0.0, 10.0, "deg", "heading noise std");
  }
};

// Failure thresholds: what counts as tipped, sliding or stuck.
struct OutcomeParams {
  double time_limit_s = 60.0;
  double tip_roll_deg = 40.0;
  double tip_pitch_deg = 45.0;
  double slide_lateral_mps = 0.6;  // body-frame sideways speed
  double slide_time_s = 0.5;       // sustained this long
  double slide_distance_m =
      1.0;  // or slipped this far (sideways, or backwards while not reversing)
  double stuck_window_s = 10.0;
  double stuck_progress_m = 0.5;  // moved less than this over the window
  template <class V>
  void visit(V& v) {
    v.value("time_limit_s", time_limit_s, 1.0, 3600.0, "s", "timeout");
    v.value("tip_roll_deg", tip_roll_deg, 5.0, 90.0, "deg", "tipped beyond this roll");
    v.value("tip_pitch_deg", tip_pitch_deg, 5.0, 90.0, "deg", "tipped beyond this pitch");
    v.value("slide_lateral_mps", slide_lateral_mps, 0.05, 10.0, "m/s", "sliding: sideways speed");
    v.value("slide_time_s", slide_time_s, 0.0, 10.0, "s", "sliding sustained this long");
    v.value("slide_distance_m", slide_distance_m, 0.05, 100.0, "m",
            "sliding: slipped this far sideways or backwards (not reversing)");
    v.value("stuck_window_s", stuck_window_s, 1.0, 600.0, "s", "stuck: window");
    v.value("stuck_progress_m", stuck_progress_m, 0.0, 100.0, "m", "stuck: moved less than this");
  }
};

// The simulated drivetrain. MuJoCo resolves a sliding contact's friction
// direction in the inverse-inertia metric of the bodies involved, so a light
// wheel grips weakly along its rim and the skid-steer body turns at ~0.1 of
// (v_r - v_l) / track, where rigid Coulomb contacts give 1 / (1 + (L / B)^2)
// (0.55 for the Warthog). The motors' and gearboxes' inertia reflected to each
// wheel (a MuJoCo joint armature) moves it towards the Coulomb figure: 0.36 at
// 5 kg m^2 (docs/sim.md "Turning and the wheels' inertia"). 0 = none.
struct DriveParams {
  double reflected_inertia_kgm2 = 0.0;

  template <class V>
  void visit(V& v) {
    v.value("reflected_inertia_kgm2", reflected_inertia_kgm2, 0.0, 100.0, "kg m^2",
            "drivetrain inertia reflected to each wheel (MuJoCo armature); 0: none");
  }
};

struct Scenario {
  std::string name = "hill30";
  std::string robot_config = "config/sim.yaml";  // relative to the repository root
  Platform platform = Platform::kWarthog;
  DriveParams drive;
  TerrainParams terrain;
  RockParams rocks;
  StructureParams structures;
  PoseParams start;
  GoalParams goal;
  SimLidarParams lidar;
  OdometryParams odometry;
  OutcomeParams outcome;

  template <class V>
  void visit(V& v) {
    v.text("name", name, "scenario name (in trials.csv)");
    v.text("robot_config", robot_config, "robot config file the pipeline runs with");
    v.choice("platform", platform, kPlatformNames, "simulated vehicle");
    v.section("drive", drive);
    v.section("terrain", terrain);
    v.section("rocks", rocks);
    v.section("structures", structures);
    v.section("start", start);
    v.section("goal", goal);
    v.section("lidar", lidar);
    v.section("odometry", odometry);
    v.section("outcome", outcome);
  }
};

// Configuration time: parse, validate (app::ConfigError names the key, the
// value found and what is allowed), cross-check.
Scenario load_scenario_text(const std::string& yaml_text, const std::string& origin);
Scenario load_scenario_file(const std::string& path);
// "key: value  # unit, meaning" for every field.
std::string describe_scenario(const Scenario& s);

// Terrain landmarks along x (of the profile; a heightmap file has none).
[[nodiscard]] double slope_length_m(const TerrainParams& t) noexcept;
[[nodiscard]] double crest_x_m(const TerrainParams& t) noexcept;
[[nodiscard]] double plateau_end_x_m(const TerrainParams& t) noexcept;
// Where the flat ground beyond the hill starts (the structures stand past
// it): the plateau's end, or a saddle's far foot.
[[nodiscard]] double hill_end_x_m(const TerrainParams& t) noexcept;
// The far end of a generated terrain: hill_end_x_m + beyond_m.
[[nodiscard]] double terrain_end_x_m(const TerrainParams& t) noexcept;
// The x the rocks' region is measured from (rocks.from_crest_m,
// to_crest_m): the ditch's centre line for a ditch, else the crest (a
// saddle's pass top; runup_m where there is no hill: the side slope's,
// rough ground's and scan's hill, if any).
[[nodiscard]] double feature_x_m(const TerrainParams& t) noexcept;

}  // namespace ramp::sim
