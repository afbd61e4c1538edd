#include "app/sim/raycast.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ramp::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Slab test against an axis-aligned box; [t0, t1] clipped, false if missed.
bool slab(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& lo,
          const Eigen::Vector3d& hi, double& t0, double& t1) noexcept {
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-12) {
      if (o[i] < lo[i] || o[i] > hi[i]) return false;
      continue;
    }
    double a = (lo[i] - o[i]) / d[i], b = (hi[i] - o[i]) / d[i];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return false;
  }
  return true;
}

double ray_sphere(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& c,
                  double r) noexcept {
  const Eigen::Vector3d m = o - c;
  const double b = m.dot(d), cc = m.squaredNorm() - r * r;
  const double disc = b * b - cc;
  if (disc < 0.0) return -1.0;
  const double s = std::sqrt(disc);
  const double t = -b - s;
  if (t >= 0.0) return t;
  return -b + s >= 0.0 ? -b + s : -1.0;
}

// Upright cylinder: the side, then the two caps.
double ray_cylinder(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& c,
                    double r, double half_h) noexcept {
  double best = kInf;
  const double ox = o.x() - c.x(), oy = o.y() - c.y();
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > 1e-12) {
    const double b = ox * d.x() + oy * d.y(), cc = ox * ox + oy * oy - r * r;
    const double disc = b * b - a * cc;
    if (disc >= 0.0) {
      for (const double t : {(-b - std::sqrt(disc)) / a, (-b + std::sqrt(disc)) / a}) {
        if (t >= 0.0 && std::abs(o.z() + t * d.z() - c.z()) <= half_h) best = std::min(best, t);
      }
    }
  }
  if (std::abs(d.z()) > 1e-12) {
    for (const double zc : {c.z() - half_h, c.z() + half_h}) {
      const double t = (zc - o.z()) / d.z();
      const double px = ox + t * d.x(), py = oy + t * d.y();
      if (t >= 0.0 && px * px + py * py <= r * r) best = std::min(best, t);
    }
  }
  return best < kInf ? best : -1.0;
}

}  // namespace

double ray_triangle(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& a,
                    const Eigen::Vector3d& b, const Eigen::Vector3d& c) noexcept {
  const Eigen::Vector3d e1 = b - a, e2 = c - a;
  const Eigen::Vector3d p = d.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-14) return -1.0;
  const double inv = 1.0 / det;
  const Eigen::Vector3d s = o - a;
  const double u = s.dot(p) * inv;
  if (u < 0.0 || u > 1.0) return -1.0;
  const Eigen::Vector3d q = s.cross(e1);
  const double v = d.dot(q) * inv;
  if (v < 0.0 || u + v > 1.0) return -1.0;
  const double t = e2.dot(q) * inv;
  return t >= 0.0 ? t : -1.0;
}

double ray_obstacle(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                    const Obstacle& ob) noexcept {
  switch (ob.shape) {
    case ObstacleShape::kSphere:
      return ray_sphere(o, d, ob.center_m, ob.half_m.x());
    case ObstacleShape::kCylinder:
      return ray_cylinder(o, d, ob.center_m, ob.half_m.x(), ob.half_m.z());
    case ObstacleShape::kBox: {
      double t0 = 0.0, t1 = kInf;
      return slab(o, d, ob.center_m - ob.half_m, ob.center_m + ob.half_m, t0, t1) ? t0 : -1.0;
    }
  }
  return -1.0;
}

RayCaster::RayCaster(const World& world) : world_(world) {
  const Heightfield& g = world.ground;
  const std::size_t cells =
      static_cast<std::size_t>(g.cols - 1) * static_cast<std::size_t>(g.rows - 1);
  cell_min_.resize(cells);
  cell_max_.resize(cells);
  for (int r = 0; r + 1 < g.rows; ++r) {
    for (int c = 0; c + 1 < g.cols; ++c) {
      const float z[4] = {g.at(c, r), g.at(c + 1, r), g.at(c, r + 1), g.at(c + 1, r + 1)};
      const std::size_t i = static_cast<std::size_t>(r) * (g.cols - 1) + c;
      cell_min_[i] = *std::min_element(z, z + 4);
      cell_max_[i] = *std::max_element(z, z + 4);
    }
  }
}

double RayCaster::cell_hit(int c, int r, const Eigen::Vector3d& o,
                           const Eigen::Vector3d& d) const noexcept {
  const Heightfield& g = world_.ground;
  const double x0 = g.x0_m + c * g.resolution_m, y0 = g.y0_m + r * g.resolution_m;
  const double x1 = x0 + g.resolution_m, y1 = y0 + g.resolution_m;
  const Eigen::Vector3d p00(x0, y0, g.at(c, r)), p10(x1, y0, g.at(c + 1, r));
  const Eigen::Vector3d p01(x0, y1, g.at(c, r + 1)), p11(x1, y1, g.at(c + 1, r + 1));
  const double a = ray_triangle(o, d, p00, p10, p11), b = ray_triangle(o, d, p00, p11, p01);
  if (a < 0.0) return b;
  if (b < 0.0) return a;
  return std::min(a, b);
}

double RayCaster::cast_ground(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                              double max_range_m) const noexcept {
  const Heightfield& g = world_.ground;
  double t0 = 0.0, t1 = max_range_m;
  const Eigen::Vector3d lo(g.x0_m, g.y0_m, g.min_z_m), hi(g.x_max_m(), g.y_max_m(), g.max_z_m);
  if (!slab(o, d, lo, hi, t0, t1)) return -1.0;
  const double res = g.resolution_m;
  const Eigen::Vector3d start = o + t0 * d;
  int c = std::clamp(static_cast<int>(std::floor((start.x() - g.x0_m) / res)), 0, g.cols - 2);
  int r = std::clamp(static_cast<int>(std::floor((start.y() - g.y0_m) / res)), 0, g.rows - 2);
  const int step_c = d.x() > 0 ? 1 : -1, step_r = d.y() > 0 ? 1 : -1;
  const double inv_x = std::abs(d.x()) > 1e-12 ? 1.0 / d.x() : kInf;
  const double inv_y = std::abs(d.y()) > 1e-12 ? 1.0 / d.y() : kInf;
  // Ray parameter where it crosses the next cell boundary in x and in y.
  double next_x = std::isinf(inv_x) ? kInf : (g.x0_m + (c + (step_c > 0)) * res - o.x()) * inv_x;
  double next_y = std::isinf(inv_y) ? kInf : (g.y0_m + (r + (step_r > 0)) * res - o.y()) * inv_y;
  const double dt_x = std::abs(inv_x) * res, dt_y = std::abs(inv_y) * res;
  double t_cell = t0;
  while (t_cell <= t1) {
    const double t_exit = std::min({next_x, next_y, t1});
    const double za = o.z() + t_cell * d.z(), zb = o.z() + t_exit * d.z();
    const std::size_t i = static_cast<std::size_t>(r) * (g.cols - 1) + c;
    if (std::min(za, zb) <= cell_max_[i] + 1e-6 && std::max(za, zb) >= cell_min_[i] - 1e-6) {
      const double t = cell_hit(c, r, o, d);
      if (t >= 0.0 && t <= max_range_m) return t;
    }
    if (next_x < next_y) {
      c += step_c;
      t_cell = next_x;
      next_x += dt_x;
    } else {
      r += step_r;
      t_cell = next_y;
      next_y += dt_y;
    }
    if (c < 0 || r < 0 || c > g.cols - 2 || r > g.rows - 2) break;
  }
  return -1.0;
}

RayHit RayCaster::cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                       double max_range_m) const noexcept {
  RayHit hit;
  double best = cast_ground(o, d, max_range_m);
  for (const Obstacle& ob : world_.obstacles) {
    // Bounding sphere first: most rays pass far from most obstacles.
    const Eigen::Vector3d m = ob.center_m - o;
    const double along = m.dot(d), rb = ob.bound_radius_m();
    if (along < -rb || (m - along * d).squaredNorm() > rb * rb) continue;
    if (best >= 0.0 && along - rb > best) continue;
    const double t = ray_obstacle(o, d, ob);
    if (t >= 0.0 && t <= max_range_m && (best < 0.0 || t < best)) {
      best = t;
      hit.obstacle = true;
    }
  }
  hit.range_m = best;
  return hit;
}

}  // namespace ramp::sim
