// Deskewing: every return into odom with the pose at its own timestamp.
#include <atomic>
#include <cmath>

#include "ramp/core/map/rolling_terrain_map.hpp"

namespace ramp::core {

void RollingTerrainMap::deskew(const ScanSlice& slice, std::size_t n, float t_lo_s,
                               float t_hi_s) noexcept {
  std::atomic<std::uint64_t> nonfinite{0}, too_close{0}, clamped{0};
  const float min_r2 = static_cast<float>(params_.min_range_m * params_.min_range_m);
  parallel_range(n, 8192, [&](std::size_t begin, std::size_t end) {
    std::uint64_t bad = 0, close = 0, clamp = 0;
    for (std::size_t i = begin; i < end; ++i) {
      const LidarPoint& p = slice.points[i];
      height_m_[i] = NAN;
      if (!std::isfinite(p.x_m) || !std::isfinite(p.y_m) || !std::isfinite(p.z_m) ||
          !std::isfinite(p.time_s)) {
        cls_[i] = PointClass::kInvalid;
        ++bad;
        continue;
      }
      if (p.x_m * p.x_m + p.y_m * p.y_m + p.z_m * p.z_m < min_r2) {
        cls_[i] = PointClass::kInvalid;
        ++close;
        continue;
      }
      clamp += (p.time_s < t_lo_s || p.time_s > t_hi_s) ? 1 : 0;
      const std::size_t b = poses_.bin_of(p.time_s);
      const Eigen::Vector3f v =
          poses_.rotation(b) * Eigen::Vector3f(p.x_m, p.y_m, p.z_m) + poses_.translation(b);
      px_[i] = v.x();
      py_[i] = v.y();
      pz_[i] = v.z();
      bin_[i] = static_cast<std::uint16_t>(b);
      cls_[i] = PointClass::kOther;  // valid; the classifier decides
    }
    nonfinite.fetch_add(bad, std::memory_order_relaxed);
    too_close.fetch_add(close, std::memory_order_relaxed);
    clamped.fetch_add(clamp, std::memory_order_relaxed);
  });
  counters_.points_nonfinite += nonfinite.load();
  counters_.points_too_close += too_close.load();
  counters_.points_pose_clamped += clamped.load();
}

}  // namespace ramp::core
