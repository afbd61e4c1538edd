// A simulated spinning LiDAR over an analytic scene, for the map tests: a
// height field of bounded slope (marched with steps that cannot tunnel through
// it, then bisected) plus boxes (slab test).
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <vector>

#include "ramp/core/types.hpp"

namespace ramp::test {

struct Box {
  double x0, x1, y0, y1, z0, z1;
};

struct Scene {
  std::function<double(double, double)> ground_z = [](double, double) { return 0.0; };
  double max_slope_tan = 0.0;  // bound on the ground's slope: sets the march step
  std::vector<Box> boxes;
};

struct LidarModel {
  int beams = 64;
  double lowest_deg = -25.0;
  double highest_deg = 2.0;
  int columns = 720;  // per turn
  double max_range_m = 60.0;
  double turn_s = 0.1;  // time over one turn: the columns' time_s
};

inline double hit_box(const Box& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double t0 = 0.0, t1 = 1e30;
  const double lo[3] = {b.x0, b.y0, b.z0}, hi[3] = {b.x1, b.y1, b.z1};
  for (int k = 0; k < 3; ++k) {
    if (std::fabs(d[k]) < 1e-12) {
      if (o[k] < lo[k] || o[k] > hi[k]) return -1.0;
      continue;
    }
    double a = (lo[k] - o[k]) / d[k], c = (hi[k] - o[k]) / d[k];
    if (a > c) std::swap(a, c);
    t0 = std::max(t0, a);
    t1 = std::min(t1, c);
    if (t0 > t1) return -1.0;
  }
  return t0;
}

// `pose_at(t)`: sensor in odom at time t since the scan start (deskew tests
// move it). Points are returned in the sensor frame with their time_s.
inline std::vector<core::LidarPoint> simulate_scan(
    const Scene& scene, const LidarModel& m, const std::function<core::Pose3(double)>& pose_at) {
  std::vector<core::LidarPoint> out;
  out.reserve(static_cast<std::size_t>(m.beams * m.columns));
  for (int c = 0; c < m.columns; ++c) {
    const double t = m.turn_s * c / m.columns;
    const core::Pose3 pose = pose_at(t);
    const double az = 2.0 * M_PI * c / m.columns;
    for (int b = 0; b < m.beams; ++b) {
      const double el =
          (m.lowest_deg + (m.highest_deg - m.lowest_deg) * b / std::max(1, m.beams - 1)) * M_PI /
          180.0;
      const Eigen::Vector3d dir_s(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                  std::sin(el));
      const Eigen::Vector3d o = pose.translation_m;
      const Eigen::Vector3d d = pose.rotation * dir_s;
      double best = m.max_range_m + 1.0;
      for (const Box& bx : scene.boxes) {
        const double tb = hit_box(bx, o, d);
        if (tb > 0.0 && tb < best) best = tb;
      }
      // March the height field with the largest step its slope bound allows
      // (one step on flat ground), then bisect the crossing.
      const double dxy = std::hypot(d.x(), d.y());
      const double closing = -d.z() + scene.max_slope_tan * dxy;
      if (closing > 1e-9) {
        double s = 0.0;
        double h = o.z() - scene.ground_z(o.x(), o.y());
        while (s < best && h > 1e-4) {
          const double step = std::max(h / closing, 0.02);
          const Eigen::Vector3d p = o + (s + step) * d;
          const double h_next = p.z() - scene.ground_z(p.x(), p.y());
          if (h_next <= 0.0) {
            double above = s, below = s + step;
            for (int it = 0; it < 30; ++it) {
              const double mid = 0.5 * (above + below);
              const Eigen::Vector3d q = o + mid * d;
              (q.z() - scene.ground_z(q.x(), q.y()) > 0.0 ? above : below) = mid;
            }
            s = below;
            h = 0.0;
            break;
          }
          s += step;
          h = h_next;
          if (s > m.max_range_m) break;
        }
        if (h <= 1e-4 && s < best) best = s;
      }
      if (best > m.max_range_m) continue;
      const Eigen::Vector3d p_s = dir_s * best;
      core::LidarPoint lp;
      lp.x_m = static_cast<float>(p_s.x());
      lp.y_m = static_cast<float>(p_s.y());
      lp.z_m = static_cast<float>(p_s.z());
      lp.time_s = static_cast<float>(t);
      lp.ring = static_cast<std::uint16_t>(b);
      out.push_back(lp);
    }
  }
  return out;
}

inline core::Pose3 pose_xyz(double x, double y, double z, double pitch_rad = 0.0) {
  core::Pose3 p;
  p.translation_m = Eigen::Vector3d(x, y, z);
  p.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()));
  return p;
}

}  // namespace ramp::test
