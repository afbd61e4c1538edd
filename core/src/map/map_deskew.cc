// Deskewing: every return into odom with the pose at its own timestamp.
#include <algorithm>
#include <atomic>
#include <cfloat>
#include <cmath>

#include "ramp/core/map/rolling_terrain_map.hpp"

namespace ramp::core {

namespace {

// One run of points sharing a pose: separate, restrict-qualified arrays so the
// loop vectorises. Counts into bad / close / clamp.
void transform_run(const LidarPoint* __restrict pts, std::size_t n, const Eigen::Matrix3f& R,
                   const Eigen::Vector3f& T, float min_r2, float t_lo_s, float t_hi_s,
                   float* __restrict px, float* __restrict py, float* __restrict pz,
                   PointClass* __restrict cls, std::uint64_t& bad_out,
                   std::uint64_t& close_out, std::uint64_t& clamp_out) noexcept {
  const float r00 = R(0, 0), r01 = R(0, 1), r02 = R(0, 2), r10 = R(1, 0), r11 = R(1, 1),
              r12 = R(1, 2), r20 = R(2, 0), r21 = R(2, 1), r22 = R(2, 2);
  const float tx = T.x(), ty = T.y(), tz = T.z();
  std::uint64_t bad = 0, close = 0, clamp = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const float x = pts[k].x_m, y = pts[k].y_m, z = pts[k].z_m, t = pts[k].time_s;
    const bool finite = std::fabs(x) <= FLT_MAX && std::fabs(y) <= FLT_MAX &&
                        std::fabs(z) <= FLT_MAX && std::fabs(t) <= FLT_MAX;
    const float r2 = x * x + y * y + z * z;
    const bool near = finite && r2 < min_r2;
    const bool ok = finite && !near;
    bad += !finite;
    close += near;
    clamp += ok && (t < t_lo_s || t > t_hi_s);
    px[k] = ok ? r00 * x + r01 * y + r02 * z + tx : 0.0f;
    py[k] = ok ? r10 * x + r11 * y + r12 * z + ty : 0.0f;
    pz[k] = ok ? r20 * x + r21 * y + r22 * z + tz : 0.0f;
    cls[k] = ok ? PointClass::kOther : PointClass::kInvalid;  // valid: the classifier decides
  }
  bad_out += bad;
  close_out += close;
  clamp_out += clamp;
}

}  // namespace

void RollingTerrainMap::deskew(const ScanSlice& slice, std::size_t n, float t_lo_s,
                               float t_hi_s) noexcept {
  std::atomic<std::uint64_t> nonfinite{0}, too_close{0}, clamped{0};
  const float min_r2 = static_cast<float>(params_.min_range_m * params_.min_range_m);
  parallel_range(n, 8192, [&](std::size_t begin, std::size_t end) {
    std::uint64_t bad = 0, close = 0, clamp = 0;
    const LidarPoint* __restrict pts = slice.points;
    float* __restrict px = px_.data();
    float* __restrict py = py_.data();
    float* __restrict pz = pz_.data();
    PointClass* __restrict cls = cls_.data();
    // Pose bin of every point (its time; NaN gives bin 0, the point is dropped
    // below). update() binned them at the configured step already.
    std::uint16_t* bin = bin_.data();
    if (poses_.configured_step()) {
      const auto last = static_cast<std::uint16_t>(poses_.bins() - 1);
      for (std::size_t i = begin; i < end; ++i) bin[i] = std::min(bin[i], last);
    } else {
      for (std::size_t i = begin; i < end; ++i) {
        bin[i] = static_cast<std::uint16_t>(poses_.bin_of(pts[i].time_s));
      }
    }
    // Runs of points in one bin (a scan is in time order: runs of hundreds)
    // share the transform: branch-free, vectorised loop per run. A dropped
    // return gets (0, 0, 0) so later passes may read it without a test.
    for (std::size_t i = begin; i < end;) {
      const std::uint16_t b = bin_[i];
      std::size_t j = i + 1;
      while (j < end && bin_[j] == b) ++j;
      const Eigen::Matrix3f& R = poses_.rotation(b);
      const Eigen::Vector3f& T = poses_.translation(b);
      transform_run(pts + i, j - i, R, T, min_r2, t_lo_s, t_hi_s, px + i, py + i, pz + i,
                    cls + i, bad, close, clamp);
      i = j;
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
