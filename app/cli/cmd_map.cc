// `ramp map`: one scan through the mapping core (the same code as the robot),
// written as a map directory; with --labels, the ground classifier's score.
#include <array>
#include <cmath>
#include <cstdio>
#include <exception>
#include <optional>
#include <string>

#include "app/cli/arg_parse.hpp"
#include "app/cli/commands.hpp"
#include "app/config/settings.hpp"
#include "app/io/cloud_reader.hpp"
#include "app/io/map_writer.hpp"
#include "ramp/core/map/ground_score.hpp"
#include "ramp/core/map/rolling_terrain_map.hpp"

namespace ramp::app {
namespace {

// Ground cells and the height of the tallest obstacle return per exported cell.
MapOverlay make_overlay(const core::RollingTerrainMap& map, const core::TerrainMap& tm) {
  MapOverlay o;
  const auto cells = static_cast<std::size_t>(tm.width) * static_cast<std::size_t>(tm.height);
  o.ground_mask.assign(cells, 0);
  o.obstacle_height_m.assign(cells, NAN);
  o.band_low_m = map.params().ground.obstacle_min_height_m;
  o.band_high_m = map.params().ground.obstacle_max_height_m;
  const core::MapPointsView v = map.last_points();
  for (std::size_t i = 0; i < v.cls.size(); ++i) {
    const bool ground = v.cls[i] == core::PointClass::kGround;
    if (!ground && v.cls[i] != core::PointClass::kObstacle) continue;
    const int c =
        static_cast<int>(std::floor((v.origin_x_m + v.x_m[i] - tm.origin_x_m) / tm.resolution_m));
    const int r =
        static_cast<int>(std::floor((v.origin_y_m + v.y_m[i] - tm.origin_y_m) / tm.resolution_m));
    if (!tm.contains(c, r)) continue;
    const std::size_t k = tm.index(c, r);
    if (ground) {
      o.ground_mask[k] = 1;
    } else {
      const float h = v.height_above_ground_m[i];
      if (std::isnan(o.obstacle_height_m[k]) || h > o.obstacle_height_m[k]) {
        o.obstacle_height_m[k] = h;
      }
    }
  }
  return o;
}

}  // namespace

int cmd_map(int argc, char** argv) {
  std::string cloud, labels, config, out;
  std::optional<core::MapMethod> method;
  std::array<double, 6> pose{};
  CLI::App app(
      "One scan through the mapping core (the same code as the robot), written as a map "
      "directory: DIR/map.pgm, map.yaml, elevation.npy, slope.npy, ascent_yaw.npy, "
      "ground_mask.npy and map.png. With --labels, prints ground precision, recall and F1.",
      "ramp map");
  setup_command(app);
  app.add_option("--cloud", cloud, "KITTI .bin (float32 x y z intensity) or .pcd")
      ->required()
      ->type_name("FILE");
  app.add_option("--labels", labels, "SemanticKITTI .label of the cloud: score the ground")
      ->type_name("FILE");
  add_number_list(app, "--pose", pose, {"x", "y", "z", "roll", "pitch", "yaw"},
                  "the sensor in odom (m, rad)")
      ->default_str("0,0,0,0,0,0");
  add_choice(app, "--method", method, core::kMapMethodNames,
             "mapping method (default: map.method of the config)");
  app.add_option("--config", config, "configuration whose map section is used")->type_name("FILE");
  app.add_option("--out", out, "the map directory to write")->required()->type_name("DIR");
  if (const auto rc = parse_command_line(app, argc, argv)) return *rc;
  try {
    core::MapParams params =
        map_params(config.empty() ? default_settings() : load_settings_file(config));
    if (method) params.method = *method;
    const auto points = read_cloud(cloud);
    core::RollingTerrainMap map(params);
    core::StampedPose sp;
    sp.pose.translation_m = Eigen::Vector3d(pose[0], pose[1], pose[2]);
    sp.pose.rotation = Eigen::AngleAxisd(pose[5], Eigen::Vector3d::UnitZ()) *
                       Eigen::AngleAxisd(pose[4], Eigen::Vector3d::UnitY()) *
                       Eigen::AngleAxisd(pose[3], Eigen::Vector3d::UnitX());
    const core::ScanSlice slice{points.data(), points.size(), 0.0};
    if (map.update(slice, {&sp, 1}) != core::MapUpdateStatus::kOk) {
      std::fprintf(stderr, "ramp map: update failed\n");
      return 1;
    }
    core::TerrainMap tm;
    map.prepare(tm);
    if (!map.export_to(tm)) {
      std::fprintf(stderr, "ramp map: export failed\n");
      return 1;
    }
    write_map_dir(out, tm, make_overlay(map, tm));
    const core::MapCounters& c = map.counters();
    std::printf(
        "points %llu: ground %llu, obstacle %llu, other %llu; rejected: non-finite %llu, "
        "self-hit %llu, out of map %llu, over capacity %llu\n",
        static_cast<unsigned long long>(c.points_in),
        static_cast<unsigned long long>(c.points_ground),
        static_cast<unsigned long long>(c.points_obstacle),
        static_cast<unsigned long long>(c.points_other),
        static_cast<unsigned long long>(c.points_nonfinite),
        static_cast<unsigned long long>(c.points_too_close),
        static_cast<unsigned long long>(c.points_out_of_map),
        static_cast<unsigned long long>(c.points_over_capacity));
    if (!labels.empty()) {
      const auto lab = read_labels(labels);
      if (lab.size() != points.size()) {
        std::fprintf(stderr, "ramp map: %zu labels for %zu points\n", lab.size(), points.size());
        return 1;
      }
      const core::LabelSet set = core::guess_label_set(lab);
      const core::GroundScore s = core::score_ground(points, lab, map.last_points().cls, set);
      std::printf(
          "ground (%s protocol): precision %.2f recall %.2f F1 %.2f  (tp %llu fp %llu fn %llu)\n",
          set == core::LabelSet::kSemanticKitti ? "SemanticKITTI" : "RELLIS-3D", s.precision(),
          s.recall(), s.f1(), static_cast<unsigned long long>(s.true_ground),
          static_cast<unsigned long long>(s.false_ground),
          static_cast<unsigned long long>(s.missed_ground));
    }
    std::printf(
        "wrote %s/map.pgm map.yaml elevation.npy slope.npy ascent_yaw.npy ground_mask.npy "
        "map.png\n",
        out.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ramp map: %s\n", e.what());
    return 1;
  }
}

}  // namespace ramp::app
