// The sensor's shadow (issue 12): the unknown cells where an obstacle of
// obstacle_min_height_m, standing on the ground extrapolated from the last
// ground seen on the ray (its height and its rise along the ray), would be
// below the line of sight: the lowest beam in that direction, or terrain or an
// obstacle rising above that line nearer the sensor. The plateau behind a
// rounded crest is hidden; a slope climbing on past its last ground cell is not,
// and neither are the gaps between a LiDAR's rings on flat ground: a beam passes
// low enough over them to hit such an obstacle. Marked per update
// (shadow_seq_ == seq_), so nothing is cleared.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "ramp/core/map/rolling_terrain_map.hpp"

namespace ramp::core {
namespace {
// Shortest baseline of a rise taken from two ground heights on a ray.
constexpr float kRiseBase_m = 0.5f;
}  // namespace

int RollingTerrainMap::fov_bin(double yaw_rad) noexcept {
  const double turns = yaw_rad / (2.0 * std::numbers::pi);
  const auto b = static_cast<int>(std::floor((turns - std::floor(turns)) * kFovBins));
  return std::clamp(b, 0, kFovBins - 1);
}

// The lowest return's elevation (tangent) per direction, from this update's points.
void RollingTerrainMap::update_fov(std::size_t n, double stamp_s) noexcept {
  if (!(params_.shadow_range_m > 0.0)) return;
  const Eigen::Vector3f& o = poses_.translation(0);
  std::fill(fov_min_.begin(), fov_min_.end(), INFINITY);
  for (std::size_t i = 0; i < n; ++i) {
    if (cls_[i] == PointClass::kInvalid) continue;
    const float dx = px_[i] - o.x(), dy = py_[i] - o.y(), dz = pz_[i] - o.z();
    const float h = std::sqrt(dx * dx + dy * dy);
    if (!(h > 0.0f)) continue;
    const int b = fov_bin(std::atan2(dy, dx));
    fov_min_[b] = std::min(fov_min_[b], dz / h);
  }
  for (int b = 0; b < kFovBins; ++b) {
    if (fov_min_[b] == INFINITY) continue;
    fov_tan_[b] = fov_min_[b];
    fov_stamp_s_[b] = stamp_s;
  }
}

void RollingTerrainMap::update_shadow(double sensor_x_m, double sensor_y_m, double sensor_z_m,
                                      double now_s) noexcept {
  if (!(params_.shadow_range_m > 0.0)) return;
  const double res = params_.resolution_m;
  const auto sz = static_cast<float>(sensor_z_m);
  const auto h_min = static_cast<float>(params_.ground.obstacle_min_height_m);
  const auto max_rise =
      static_cast<float>(std::tan(params_.ground.max_ground_slope_deg * std::numbers::pi / 180.0));
  const int steps = static_cast<int>(std::ceil(params_.shadow_range_m / res));
  const int c0 = window_.col_of(sensor_x_m), r0 = window_.row_of(sensor_y_m);
  const float under = window_.contains(c0, r0) ? elevation_m_[window_.index(c0, r0)] : NAN;
  const float ground0_z =
      std::isfinite(under) ? under : sz - static_cast<float>(params_.sensor_height_m);
  // Rays one cell apart at the range's end: every cell of the disc is crossed.
  const int rays = std::max(8, static_cast<int>(std::ceil(2.0 * std::numbers::pi * steps)));
  for (int a = 0; a < rays; ++a) {
    const double yaw = 2.0 * std::numbers::pi * a / rays;
    const double dx = res * std::cos(yaw), dy = res * std::sin(yaw);
    // The lowest beam's elevation in this direction (the lowest return of the
    // last scans): ground below it is out of the field of view, as the plateau
    // is for a sensor pitched up the slope. No return lately: nothing seen.
    const int bin = fov_bin(yaw);
    const bool fresh = now_s - fov_stamp_s_[bin] <= kFovMaxAge_s;
    float max_tan = fresh ? fov_tan_[bin] : INFINITY;  // steepest line of sight so far
    // Ground reference: the last ground seen on the ray (at first the ground
    // under the sensor), and the newest ground at least kRiseBase_m before it.
    float last_z = ground0_z, last_d = 0.0f;
    float base_z = ground0_z, base_d = 0.0f;
    float last_rise = 0.0f;  // the ground's rise per metre along the ray at last_d
    int prev_c = window_.col_of(sensor_x_m), prev_r = window_.row_of(sensor_y_m);
    for (int t = 1; t <= steps; ++t) {
      const int c = window_.col_of(sensor_x_m + t * dx);
      const int r = window_.row_of(sensor_y_m + t * dy);
      if (c == prev_c && r == prev_r) continue;
      prev_c = c, prev_r = r;
      if (!window_.contains(c, r)) break;
      const std::size_t s = window_.index(c, r);
      const auto d = static_cast<float>(t * res);
      const CellState st = state_[s];
      if (st == CellState::kOccupied) {
        max_tan = INFINITY;  // everything behind an obstacle is out of sight
        continue;
      }
      const float e = std::isfinite(elevation_m_[s]) ? elevation_m_[s]
                      : mean_w_[s] != 0.0f           ? mean_z_m_[s]
                                                     : NAN;
      if (std::isfinite(e)) {
        // The ground's rise along the ray: from the slope layer, else (too few
        // supported cells for a normal, as in a standing robot's sparse rings)
        // from the base.
        if (d - last_d >= kRiseBase_m) base_z = last_z, base_d = last_d;
        const float xi = slope_rad_[s];
        const float rise =
            std::isfinite(xi) && std::isfinite(ascent_yaw_rad_[s])
                ? std::tan(xi) * std::cos(static_cast<float>(yaw) - ascent_yaw_rad_[s])
                : (e - base_z) / (d - base_d);
        last_z = e, last_d = d;
        last_rise = std::clamp(rise, -max_rise, max_rise);
        max_tan = std::max(max_tan, (e - sz) / d);
      }
      if (st == CellState::kUnknown &&
          (last_z + last_rise * (d - last_d) + h_min - sz) / d < max_tan) {
        shadow_seq_[s] = seq_;
      }
    }
  }
}

}  // namespace ramp::core
