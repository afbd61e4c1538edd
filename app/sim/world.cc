#include "app/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "app/sim/terrain_profile.hpp"
#include "app/sim/terrain_rough.hpp"
#include "app/sim/terrain_scan.hpp"
#include "app/sim/terrain_shapes.hpp"

namespace ramp::sim {
namespace {

std::string resolve(const std::string& base_dir, const std::string& file) {
  return file.front() == '/' ? file : base_dir + "/" + file;
}

// The profile plus relief(x, y) on the terrain grid.
template <class F>
Heightfield profile_plus(const TerrainParams& t, const F& relief) {
  Heightfield h = terrain_grid(t);
  for (int c = 0; c < h.cols; ++c) {
    const double x = h.x0_m + c * t.resolution_m, base = profile_m(t, x);
    for (int r = 0; r < h.rows; ++r) {
      const double y = h.y0_m + r * t.resolution_m;
      h.z_m[static_cast<std::size_t>(r) * h.cols + c] = static_cast<float>(base + relief(x, y));
    }
  }
  return h;
}

Heightfield saddle_field(const TerrainParams& t) {
  Heightfield h = terrain_grid(t);
  for (int r = 0; r < h.rows; ++r) {
    for (int c = 0; c < h.cols; ++c) {
      h.z_m[static_cast<std::size_t>(r) * h.cols + c] =
          static_cast<float>(saddle_m(t, h.x0_m + c * t.resolution_m, h.y0_m + r * t.resolution_m));
    }
  }
  return h;
}

Heightfield scan_field(const TerrainParams& t, const std::string& base_dir) {
  Heightfield h = terrain_grid(t);
  rasterise_scan(
      t, read_scan_ground(t, resolve(base_dir, t.scan_file), resolve(base_dir, t.scan_label_file)),
      h);
  for (int c = 0; c < h.cols; ++c) {
    const double base = profile_m(t, h.x0_m + c * t.resolution_m);
    for (int r = 0; r < h.rows; ++r) {
      float& z = h.z_m[static_cast<std::size_t>(r) * h.cols + c];
      z = static_cast<float>(z + base);
    }
  }
  return h;
}

Heightfield file_field(const TerrainParams& t, const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("terrain.heightmap_file: cannot open '" + path + "'");
  Heightfield h;
  h.resolution_m = t.resolution_m;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::vector<float> values;
    for (float z; row >> z;) values.push_back(z);
    if (values.empty()) continue;
    if (h.cols == 0) h.cols = static_cast<int>(values.size());
    if (static_cast<int>(values.size()) != h.cols) {
      throw std::runtime_error("terrain.heightmap_file: row " + std::to_string(h.rows + 1) +
                               " has " + std::to_string(values.size()) + " heights, allowed: " +
                               std::to_string(h.cols) + " like the first row");
    }
    h.z_m.insert(h.z_m.end(), values.begin(), values.end());
    ++h.rows;
  }
  if (h.rows < 2 || h.cols < 2) {
    throw std::runtime_error("terrain.heightmap_file: '" + path + "' needs at least 2 x 2 heights");
  }
  h.x0_m = -kMarginBehindStart_m;
  h.y0_m = -(h.rows - 1) * t.resolution_m / 2;
  return h;
}

// Stage 1: the ground, one generator a kind.
Heightfield ground_field(const TerrainParams& t, std::uint64_t seed, const std::string& base_dir) {
  if (!t.heightmap_file.empty()) return file_field(t, resolve(base_dir, t.heightmap_file));
  switch (t.kind) {
    case TerrainKind::kProfile:
      return profile_field(t);
    case TerrainKind::kSideSlope:
      return profile_plus(t, [&](double, double y) { return side_slope_m(t, y); });
    case TerrainKind::kDitch:
      return profile_plus(t, [&](double x, double) { return ditch_m(t, x); });
    case TerrainKind::kSaddle:
      return saddle_field(t);
    case TerrainKind::kRough:
      return profile_plus(t, RoughNoise(t, rough_seed(seed)));
    case TerrainKind::kScan:
      return scan_field(t, base_dir);
  }
  return profile_field(t);
}

// Stage 2: rocks from the trial seed, past the terrain's feature x.
void place_rocks(const Scenario& s, const Heightfield& g, SplitMix64& rng,
                 std::vector<Obstacle>& out) {
  const auto& r = s.rocks;
  const double feature = feature_x_m(s.terrain);
  constexpr int kAttempts = 200;
  for (int i = 0; i < r.count; ++i) {
    for (int a = 0; a < kAttempts; ++a) {
      Obstacle o;
      o.shape = r.shape;
      const double size = rng.uniform(r.size_min_m, r.size_max_m);
      const double x = feature + rng.uniform(r.from_crest_m, r.to_crest_m);
      const double y = rng.uniform(-r.half_width_m, r.half_width_m);
      const double h = r.height_m > 0.0 ? r.height_m : 2.0 * size;
      const double ground = g.height_m(x, y);
      switch (r.shape) {
        case ObstacleShape::kSphere:
          o.half_m = {size, size, size};
          o.center_m = {x, y, ground + 0.5 * size};  // half buried, as a boulder sits
          break;
        case ObstacleShape::kCylinder:
          o.half_m = {size, size, h / 2};
          o.center_m = {x, y, ground + h / 2};
          break;
        case ObstacleShape::kBox:
          o.half_m = {size, size, h / 2};
          o.center_m = {x, y, ground + h / 2};
          break;
      }
      const double reach = std::max(o.half_m.x(), o.half_m.y());
      bool ok = std::hypot(x - s.goal.x_m, y - s.goal.y_m) >=
                s.goal.radius_m + reach + r.goal_clearance_m;
      for (const auto& p : out) {
        const double d = std::hypot(x - p.center_m.x(), y - p.center_m.y());
        ok = ok && d >= reach + std::max(p.half_m.x(), p.half_m.y()) + r.min_gap_m;
      }
      if (ok) {
        out.push_back(o);
        break;
      }
    }
  }
}

// Stage 3: the row of structures on the flat ground past the hill.
void place_structures(const Scenario& s, const Heightfield& g, std::vector<Obstacle>& out) {
  const auto& st = s.structures;
  const double x = hill_end_x_m(s.terrain) + st.past_plateau_m + st.side_m / 2;
  for (int i = 0; i < st.count; ++i) {
    Obstacle o;
    o.shape = ObstacleShape::kBox;
    o.structure = true;
    const double y = (i - (st.count - 1) / 2.0) * st.spacing_m;
    o.half_m = {st.side_m / 2, st.side_m / 2, st.height_m / 2};
    o.center_m = {x, y, g.height_m(x, y) + st.height_m / 2};
    out.push_back(o);
  }
}

}  // namespace

double SplitMix64::normal() noexcept {
  const double u1 = std::max(uniform(0.0, 1.0), 1e-300);
  const double u2 = uniform(0.0, 1.0);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

double Heightfield::height_m(double x_m, double y_m) const noexcept {
  const double u = std::clamp((x_m - x0_m) / resolution_m, 0.0, cols - 1.0);
  const double v = std::clamp((y_m - y0_m) / resolution_m, 0.0, rows - 1.0);
  const int c = std::min(static_cast<int>(u), cols - 2);
  const int r = std::min(static_cast<int>(v), rows - 2);
  const double fu = u - c, fv = v - r;
  const double z00 = at(c, r), z11 = at(c + 1, r + 1);
  // Below the diagonal: triangle (00, 10, 11); above: (00, 11, 01).
  if (fu >= fv) return z00 + fu * (at(c + 1, r) - z00) + fv * (z11 - at(c + 1, r));
  return z00 + fv * (at(c, r + 1) - z00) + fu * (z11 - at(c, r + 1));
}

World build_world(const Scenario& s, std::uint64_t seed, const std::string& base_dir) {
  World w;
  w.ground = ground_field(s.terrain, seed, base_dir);
  const auto [lo, hi] = std::minmax_element(w.ground.z_m.begin(), w.ground.z_m.end());
  w.ground.min_z_m = *lo;
  w.ground.max_z_m = *hi;
  SplitMix64 rng(seed);
  place_rocks(s, w.ground, rng, w.obstacles);
  place_structures(s, w.ground, w.obstacles);
  return w;
}

}  // namespace ramp::sim
