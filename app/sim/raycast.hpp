// Ray casting against the world for the simulated LiDAR: a grid walk over
// the heightfield cells (Amanatides-Woo) with exact ray-triangle tests on
// the cells whose height range the ray crosses, plus exact ray tests for the
// obstacles after a bounding-sphere check. mj_ray tests every heightfield
// cell and is ~100x slower (FIELD-NOTES). Thread-safe (const), no allocation.
#pragma once

#include <Eigen/Geometry>  // cross()
#include <vector>

#include "app/sim/world.hpp"

namespace ramp::sim {

struct RayHit {
  double range_m = -1.0;  // < 0: nothing within the range
  bool obstacle = false;
};

class RayCaster {
 public:
  explicit RayCaster(const World& world);
  // dir must be a unit vector; world frame.
  [[nodiscard]] RayHit cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                            double max_range_m) const noexcept;
  // The heightfield alone (tests compare it with a brute-force search).
  [[nodiscard]] double cast_ground(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                                   double max_range_m) const noexcept;

 private:
  [[nodiscard]] double cell_hit(int col, int row, const Eigen::Vector3d& o,
                                const Eigen::Vector3d& d) const noexcept;

  const World& world_;
  std::vector<float> cell_min_, cell_max_;  // height range of each cell
};

// Möller-Trumbore: distance along d to triangle (a, b, c), or -1.
double ray_triangle(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& a,
                    const Eigen::Vector3d& b, const Eigen::Vector3d& c) noexcept;
// Distance to an obstacle's surface, or -1.
double ray_obstacle(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                    const Obstacle& ob) noexcept;

}  // namespace ramp::sim
