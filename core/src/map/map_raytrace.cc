// The raytracing baseline of pipelines 1 and 2, as ROS costmap_2d does it:
// a 2-D Bresenham line from the sensor's cell to every return clears cells to
// free (rays longer than raytrace_range_m clear only that far; rays are clipped
// at the window's edge), then returns in the obstacle band mark occupied
// (accumulate_ground). The band is measured above the classifier's local ground,
// not as an absolute z as costmap_2d does: on a 30 deg hill an absolute band
// would mark the hill itself, and the comparison is about free space.
#include <algorithm>
#include <cmath>

#include "ramp/core/map/rolling_terrain_map.hpp"

namespace ramp::core {

void RollingTerrainMap::raytrace(std::size_t n) noexcept {
  const double res = params_.resolution_m;
  const float inv_res = static_cast<float>(1.0 / res);
  const float range = static_cast<float>(params_.raytrace_range_m);
  // Window edges in the points' local frame, pulled in a little so the last
  // cell of a clipped ray is inside.
  const float eps = static_cast<float>(1e-3 * res);
  const float x_lo = static_cast<float>((window_.origin_col() - base_col_) * res) + eps;
  const float x_hi =
      static_cast<float>((window_.origin_col() + window_.side() - base_col_) * res) - eps;
  const float y_lo = static_cast<float>((window_.origin_row() - base_row_) * res) + eps;
  const float y_hi =
      static_cast<float>((window_.origin_row() + window_.side() - base_row_) * res) - eps;
  std::uint32_t* free_seq = free_seq_.data();
  std::uint64_t rays = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (cls_[i] == PointClass::kInvalid) continue;
    const Eigen::Vector3f& o = poses_.translation(bin_[i]);
    float ex = px_[i] - o.x();
    float ey = py_[i] - o.y();
    const float len = std::sqrt(ex * ex + ey * ey);
    float t = len > range ? range / len : 1.0f;
    // Clip the far end to the window (the sensor is inside it).
    if (o.x() + t * ex > x_hi) t = std::min(t, (x_hi - o.x()) / ex);
    if (o.x() + t * ex < x_lo) t = std::min(t, (x_lo - o.x()) / ex);
    if (o.y() + t * ey > y_hi) t = std::min(t, (y_hi - o.y()) / ey);
    if (o.y() + t * ey < y_lo) t = std::min(t, (y_lo - o.y()) / ey);
    t = std::max(t, 0.0f);
    ex = o.x() + t * ex;
    ey = o.y() + t * ey;
    int c = base_col_ + static_cast<int>(std::floor(o.x() * inv_res));
    int r = base_row_ + static_cast<int>(std::floor(o.y() * inv_res));
    const int c1 = base_col_ + static_cast<int>(std::floor(ex * inv_res));
    const int r1 = base_row_ + static_cast<int>(std::floor(ey * inv_res));
    if (!window_.contains(c, r) || !window_.contains(c1, r1)) continue;
    const int dx = std::abs(c1 - c);
    const int dy = std::abs(r1 - r);
    const int sx = c < c1 ? 1 : -1;
    const int sy = r < r1 ? 1 : -1;
    int sc = window_.wrap(c);
    int sr = window_.wrap(r);
    int err = dx - dy;
    ++rays;
    for (;;) {
      free_seq[window_.slot_index(sc, sr)] = seq_;
      if (c == c1 && r == r1) break;
      const int e2 = 2 * err;
      if (e2 > -dy) {
        err -= dy;
        c += sx;
        sc = window_.wrap_near(sc + sx);
      }
      if (e2 < dx) {
        err += dx;
        r += sy;
        sr = window_.wrap_near(sr + sy);
      }
    }
  }
  counters_.rays_traced += rays;
}

}  // namespace ramp::core
