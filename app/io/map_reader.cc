#include "app/io/map_reader.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "app/io/image_io.hpp"

namespace ramp::app {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const std::string& path, const std::string& why) {
  throw std::runtime_error(path + ": " + why);
}

core::CellState classify(std::uint8_t v, bool negate, double occupied_thresh, double free_thresh) {
  // The three values map_saver writes, exactly; anything else by threshold.
  if (!negate) {
    if (v == 254) return core::CellState::kFree;
    if (v == 0) return core::CellState::kOccupied;
    if (v == 205) return core::CellState::kUnknown;
  }
  const double p = negate ? v / 255.0 : (255.0 - v) / 255.0;
  if (p > occupied_thresh) return core::CellState::kOccupied;
  if (p < free_thresh) return core::CellState::kFree;
  return core::CellState::kUnknown;
}

// Optional float layer of the map's size, row 0 = lowest y. False if absent.
bool read_layer(const fs::path& path, const core::TerrainMap& map, std::vector<float>& out) {
  if (!fs::exists(path)) return false;
  int rows = 0, cols = 0;
  std::vector<float> data = read_npy_f32(path.string(), rows, cols);
  if (rows != map.height || cols != map.width) {
    fail(path.string(), "shape (" + std::to_string(rows) + ", " + std::to_string(cols) +
                            ") does not match the map (" + std::to_string(map.height) + ", " +
                            std::to_string(map.width) + ")");
  }
  out = std::move(data);
  return true;
}

// Slope and steepest-ascent yaw from central differences of the elevation.
void derive_from_elevation(core::TerrainMap& map, bool need_slope, bool need_yaw) {
  const double two_res = 2.0 * map.resolution_m;
  for (int r = 1; r + 1 < map.height; ++r) {
    for (int c = 1; c + 1 < map.width; ++c) {
      const float e_w = map.elevation_m[map.index(c - 1, r)];
      const float e_e = map.elevation_m[map.index(c + 1, r)];
      const float e_s = map.elevation_m[map.index(c, r - 1)];
      const float e_n = map.elevation_m[map.index(c, r + 1)];
      if (!std::isfinite(e_w) || !std::isfinite(e_e) || !std::isfinite(e_s) ||
          !std::isfinite(e_n)) {
        continue;
      }
      const double gx = (e_e - e_w) / two_res;
      const double gy = (e_n - e_s) / two_res;
      const std::size_t i = map.index(c, r);
      if (need_slope) map.slope_rad[i] = static_cast<float>(std::atan(std::hypot(gx, gy)));
      if (need_yaw && std::hypot(gx, gy) > 1e-6) {
        map.ascent_yaw_rad[i] = static_cast<float>(std::atan2(gy, gx));
      }
    }
  }
}

}  // namespace

core::TerrainMap read_map_dir(const std::string& dir, MapDirInfo* info) {
  const fs::path root(dir);
  const fs::path yaml_path = root / "map.yaml";
  YAML::Node y;
  try {
    y = YAML::LoadFile(yaml_path.string());
  } catch (const YAML::Exception& e) {
    fail(yaml_path.string(), e.what());
  }
  if (!y["resolution"] || !y["origin"] || !y["origin"].IsSequence() || y["origin"].size() < 2) {
    fail(yaml_path.string(), "needs 'resolution' and 'origin: [x, y, yaw]'");
  }
  core::TerrainMap map;
  double occupied_thresh = 0.65, free_thresh = 0.196;
  bool negate = false;
  std::string image = "map.pgm";
  try {
    map.resolution_m = y["resolution"].as<double>();
    map.origin_x_m = y["origin"][0].as<double>();
    map.origin_y_m = y["origin"][1].as<double>();
    if (y["origin"].size() > 2 && std::abs(y["origin"][2].as<double>()) > 1e-9) {
      fail(yaml_path.string(), "a rotated origin (yaw != 0) is not supported");
    }
    if (y["image"]) image = y["image"].as<std::string>();
    if (y["negate"]) negate = y["negate"].as<int>() != 0;
    if (y["occupied_thresh"]) occupied_thresh = y["occupied_thresh"].as<double>();
    if (y["free_thresh"]) free_thresh = y["free_thresh"].as<double>();
  } catch (const YAML::Exception& e) {
    fail(yaml_path.string(), e.what());
  }
  if (!(map.resolution_m > 0.0)) fail(yaml_path.string(), "resolution must be > 0");

  const fs::path image_path = fs::path(image).is_absolute() ? fs::path(image) : root / image;
  int width = 0, height = 0;
  const std::vector<std::uint8_t> pixels = read_pgm(image_path.string(), width, height);
  map.resize(width, height);
  for (int r = 0; r < height; ++r) {
    const int image_row = height - 1 - r;  // image row 0 is the top (highest y)
    for (int c = 0; c < width; ++c) {
      map.state[map.index(c, r)] = classify(pixels[static_cast<std::size_t>(image_row) * width + c],
                                            negate, occupied_thresh, free_thresh);
    }
  }

  MapDirInfo found;
  found.has_slope = read_layer(root / "slope.npy", map, map.slope_rad);
  found.has_elevation = read_layer(root / "elevation.npy", map, map.elevation_m);
  found.has_ascent_yaw = read_layer(root / "ascent_yaw.npy", map, map.ascent_yaw_rad);
  if (found.has_elevation && (!found.has_slope || !found.has_ascent_yaw)) {
    derive_from_elevation(map, !found.has_slope, !found.has_ascent_yaw);
    found.has_slope = true;
    found.has_ascent_yaw = true;
  }
  if (!found.has_slope) {
    // No slope layer: flat where the ground is known free, unsupported elsewhere.
    for (std::size_t i = 0; i < map.state.size(); ++i) {
      if (map.state[i] == core::CellState::kFree) map.slope_rad[i] = 0.0f;
    }
  }
  if (info != nullptr) *info = found;
  return map;
}

}  // namespace ramp::app
