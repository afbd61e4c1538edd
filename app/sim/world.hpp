// The static world of one trial: the ground heightfield and the obstacles,
// built from a scenario and the trial seed. Engine-free: the physics adapter
// turns it into a MuJoCo model, the LiDAR casts against it directly.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "app/sim/scenario.hpp"

namespace ramp::sim {

// Heights on a regular grid; each cell is split into two triangles along the
// (col, row) -> (col + 1, row + 1) diagonal, as MuJoCo triangulates.
struct Heightfield {
  double x0_m = 0.0, y0_m = 0.0;  // world position of sample (0, 0)
  double resolution_m = 0.25;
  int cols = 0, rows = 0;  // samples along x, along y
  std::vector<float> z_m;  // row-major, index row * cols + col
  float min_z_m = 0.0f, max_z_m = 0.0f;

  [[nodiscard]] float at(int col, int row) const noexcept {
    return z_m[static_cast<std::size_t>(row) * static_cast<std::size_t>(cols) +
               static_cast<std::size_t>(col)];
  }
  [[nodiscard]] double x_max_m() const noexcept { return x0_m + (cols - 1) * resolution_m; }
  [[nodiscard]] double y_max_m() const noexcept { return y0_m + (rows - 1) * resolution_m; }
  // Ground height on the triangulated surface (clamped to the edge outside).
  [[nodiscard]] double height_m(double x_m, double y_m) const noexcept;
};

struct Obstacle {
  ObstacleShape shape = ObstacleShape::kSphere;
  bool structure = false;  // a tall landmark, not a rock
  Eigen::Vector3d center_m{0, 0, 0};
  Eigen::Vector3d half_m{0, 0, 0};  // sphere: r r r; cylinder: r r h/2; box: half extents
  [[nodiscard]] double bound_radius_m() const noexcept { return half_m.norm(); }
};

struct World {
  Heightfield ground;
  std::vector<Obstacle> obstacles;
};

// Configuration time; throws std::runtime_error for an unreadable heightmap
// or scan, or a grid beyond kMaxTerrainSamples (terrain_profile.hpp).
// base_dir resolves a relative terrain.heightmap_file, scan_file, scan_label_file.
World build_world(const Scenario& s, std::uint64_t seed, const std::string& base_dir = ".");

// The trial's random stream (splitmix64): the same seed gives the same rocks
// on every standard library.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) noexcept : state_(seed) {}
  std::uint64_t next() noexcept {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform(double lo, double hi) noexcept {
    return lo + (hi - lo) * static_cast<double>(next() >> 11) * 0x1.0p-53;
  }
  // Standard normal (Box-Muller; one of the pair is dropped for simplicity).
  double normal() noexcept;

 private:
  std::uint64_t state_;
};

}  // namespace ramp::sim
