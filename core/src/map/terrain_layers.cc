// Terrain layers from ground support: elevation, normal (smallest eigenvector
// of the covariance of the supported cells within normal_radius_m), slope
// xi = acos(n_z) and Yaw(grad psi). Recomputed only for cells that got ground
// this update; a cell without enough support keeps NaN, never a guess.
#include <algorithm>
#include <cmath>

#include "ramp/core/map/rolling_terrain_map.hpp"

namespace ramp::core {
namespace {

// Smallest eigenvector of a symmetric 3x3 covariance by two steps of inverse
// iteration with the adjugate (no division, exact for a perfect plane where
// the smallest eigenvalue is 0). Returns false if the neighbourhood is
// degenerate (collinear cells).
bool smallest_eigenvector(const Eigen::Matrix3f& c, Eigen::Vector3f& n) noexcept {
  const Eigen::Vector3f r0 = c.row(0), r1 = c.row(1), r2 = c.row(2);
  const Eigen::Vector3f a0 = r1.cross(r2), a1 = r2.cross(r0), a2 = r0.cross(r1);
  Eigen::Vector3f v = a2;  // adj(C) * (0, 0, 1): start from "up"
  for (int it = 0; it < 2; ++it) {
    const float norm = v.norm();
    if (!(norm > 1e-30f)) return false;
    v /= norm;
    v = a0 * v.x() + a1 * v.y() + a2 * v.z();
  }
  const float norm = v.norm();
  if (!(norm > 1e-30f)) return false;
  n = v / norm;
  if (n.z() < 0.0f) n = -n;
  return true;
}

}  // namespace

void RollingTerrainMap::update_terrain() noexcept {
  const float res = static_cast<float>(params_.resolution_m);
  const float z0 = static_cast<float>(base_z_m_);
  // Means first, so every neighbourhood below sees this update's support.
  for (std::size_t j = 0; j < ground_cells_; ++j) {
    const std::size_t s = window_.index(ground_col_[j], ground_row_[j]);
    const GroundSum& g = sum_[j];
    const float inv = 1.0f / static_cast<float>(g.n);
    mean_[s] = MeanReturn{g.dx_m * inv, g.dy_m * inv, g.z_m * inv + z0};
  }
  const int nr = static_cast<int>(normal_half_width_.size() / 2);
  const auto min_cells = static_cast<float>(params_.normal_min_cells);
  // Normals in storage order (row by row), not scan order: the neighbourhoods
  // of consecutive cells overlap, so the mean layer streams through the cache.
  const int side = window_.side();
  const int first_col = window_.wrap(window_.origin_col());
  const int first_row = window_.wrap(window_.origin_row());
  parallel_range(static_cast<std::size_t>(side), 16, [&](std::size_t begin, std::size_t end) {
    for (std::size_t srow = begin; srow < end; ++srow) {
      const int sr = static_cast<int>(srow);
      const int row = window_.origin_row() + (sr - first_row + side) % side;
      for (int sc = 0; sc < side; ++sc) {
        const std::size_t s = window_.slot_index(sc, sr);
        if (!has_ground_now(s)) continue;
        const int col = window_.origin_col() + (sc - first_col + side) % side;
        const float zc = mean_[s].z_m;
        float cnt = 0, sx = 0, sy = 0, sz = 0, sxx = 0, sxy = 0, sxz = 0, syy = 0, syz = 0, szz = 0;
        // Row by row over the disc; a row that does not cross the buffer's seam
        // (almost all) is one contiguous run.
        const int last = window_.side() - 1;
        for (int dy = -nr; dy <= nr; ++dy) {
          if (!window_.contains(col, row + dy)) continue;
          const int w = normal_half_width_[static_cast<std::size_t>(dy + nr)];
          const int dx_lo = std::max(-w, window_.origin_col() - col);
          const int dx_hi = std::min(w, window_.origin_col() + last - col);
          const std::size_t row_slot = window_.slot_index(0, window_.wrap_near(sr + dy));
          const MeanReturn* mr = mean_.data() + row_slot;
          const float Y0 = static_cast<float>(dy) * res;
          auto tap = [&](int dx, int slot_col) {
            // Branch-free: unsupported cells (NaN) weigh 0.
            const MeanReturn& m = mr[slot_col];
            const bool ok = m.z_m == m.z_m;
            const float wgt = ok ? 1.0f : 0.0f;
            const float X = ok ? static_cast<float>(dx) * res + m.dx_m : 0.0f;
            const float Y = ok ? Y0 + m.dy_m : 0.0f;
            const float Z = ok ? m.z_m - zc : 0.0f;
            cnt += wgt;
            sx += X, sy += Y, sz += Z;
            sxx += X * X, sxy += X * Y, sxz += X * Z;
            syy += Y * Y, syz += Y * Z, szz += Z * Z;
          };
          if (sc + dx_lo >= 0 && sc + dx_hi <= last) {
            for (int dx = dx_lo; dx <= dx_hi; ++dx) tap(dx, sc + dx);
          } else {
            for (int dx = dx_lo; dx <= dx_hi; ++dx) tap(dx, window_.wrap_near(sc + dx));
          }
        }
        Eigen::Vector3f n;
        bool ok = cnt >= min_cells;
        if (ok) {
          const float inv = 1.0f / cnt;
          const float mx = sx * inv, my = sy * inv, mz = sz * inv;
          Eigen::Matrix3f c;
          c(0, 0) = sxx * inv - mx * mx;
          c(0, 1) = c(1, 0) = sxy * inv - mx * my;
          c(0, 2) = c(2, 0) = sxz * inv - mx * mz;
          c(1, 1) = syy * inv - my * my;
          c(1, 2) = c(2, 1) = syz * inv - my * mz;
          c(2, 2) = szz * inv - mz * mz;
          ok = smallest_eigenvector(c, n);
        }
        if (!ok) {
          normal_x_[s] = normal_y_[s] = normal_z_[s] = NAN;
          slope_rad_[s] = ascent_yaw_rad_[s] = NAN;
          elevation_m_[s] = zc;
          continue;
        }
        normal_x_[s] = n.x();
        normal_y_[s] = n.y();
        normal_z_[s] = n.z();
        slope_rad_[s] = std::acos(std::min(1.0f, n.z()));
        // z = zc - (nx dx + ny dy) / nz rises along -(nx, ny).
        ascent_yaw_rad_[s] = std::atan2(-n.y(), -n.x());
        // Elevation at the cell centre, from the mean return and the local plane.
        elevation_m_[s] = zc + (n.x() * mean_[s].dx_m + n.y() * mean_[s].dy_m) / n.z();
      }
    }
  });
}

}  // namespace ramp::core
