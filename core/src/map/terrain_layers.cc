// Terrain layers from ground support: elevation, normal (smallest eigenvector
// of the covariance of the supported cells within normal_radius_m), slope
// xi = acos(n_z) and Yaw(grad psi). Recomputed for the supported cells near a
// cell that got ground this update (so a normal follows its neighbours); a
// cell without enough support keeps NaN, never a guess.
//
// Speed: the mean layers are a structure of arrays with weight 0 (and zero
// offsets) where there is no support, so a neighbourhood sum needs no test.
// Away from the buffer's seams, 16 consecutive cells of a row are done at once,
// one vector lane each: every tap (dx, dy) of the disc is one unaligned load
// of 16 neighbours per layer and ten multiply-adds, the same arithmetic as the
// per-cell path (which does the seam columns).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "lane_normals.hpp"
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

// GCC/Clang generic vector: 16 lanes, lowered to whatever the target has.
using Lanes = float __attribute__((vector_size(64)));
static_assert(sizeof(Lanes) == 16 * sizeof(float));

inline Lanes load_lanes(const float* p) noexcept {
  Lanes v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

}  // namespace

void RollingTerrainMap::set_normal(std::size_t s, float cnt, float sx, float sy, float sz,
                                   float sxx, float sxy, float sxz, float syy, float syz,
                                   float szz) noexcept {
  const float zc = mean_z_m_[s];
  Eigen::Vector3f n;
  bool ok = cnt >= static_cast<float>(params_.normal_min_cells);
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
    return;
  }
  normal_x_[s] = n.x();
  normal_y_[s] = n.y();
  normal_z_[s] = n.z();
  slope_rad_[s] = std::acos(std::min(1.0f, n.z()));
  // z = zc - (nx dx + ny dy) / nz rises along -(nx, ny).
  ascent_yaw_rad_[s] = std::atan2(-n.y(), -n.x());
  // Elevation at the cell centre, from the mean return and the local plane.
  elevation_m_[s] = zc + (n.x() * mean_dx_m_[s] + n.y() * mean_dy_m_[s]) / n.z();
}

// One supported cell, any position (seams included).
void RollingTerrainMap::update_normal_cell(int sr, int row, int sc, int first_col) noexcept {
  const float res = static_cast<float>(params_.resolution_m);
  const int nr = static_cast<int>(normal_half_width_.size() / 2);
  const int side = window_.side();
  const int last = side - 1;
  const std::size_t s = window_.slot_index(sc, sr);
  const int col = window_.origin_col() + (sc - first_col + side) % side;
  const float zc = mean_z_m_[s];
  float cnt = 0, sx = 0, sy = 0, sz = 0, sxx = 0, sxy = 0, sxz = 0, syy = 0, syz = 0, szz = 0;
  for (int dy = -nr; dy <= nr; ++dy) {
    if (!window_.contains(col, row + dy)) continue;
    const int w = normal_half_width_[static_cast<std::size_t>(dy + nr)];
    const int dx_lo = std::max(-w, window_.origin_col() - col);
    const int dx_hi = std::min(w, window_.origin_col() + last - col);
    const std::size_t row_slot = window_.slot_index(0, window_.wrap_near(sr + dy));
    const float* mw = mean_w_.data() + row_slot;
    const float* mx = mean_dx_m_.data() + row_slot;
    const float* my = mean_dy_m_.data() + row_slot;
    const float* mz = mean_z_m_.data() + row_slot;
    const float Y0 = static_cast<float>(dy) * res;
    for (int dx = dx_lo; dx <= dx_hi; ++dx) {
      const int k = window_.wrap_near(sc + dx);
      const float wgt = mw[k];  // unsupported: weight 0, offsets and z 0
      const float X = wgt * (static_cast<float>(dx) * res) + mx[k];
      const float Y = wgt * Y0 + my[k];
      const float Z = mz[k] - wgt * zc;
      cnt += wgt;
      sx += X, sy += Y, sz += Z;
      sxx += X * X, sxy += X * Y, sxz += X * Z;
      syy += Y * Y, syz += Y * Z, szz += Z * Z;
    }
  }
  set_normal(s, cnt, sx, sy, sz, sxx, sxy, sxz, syy, syz, szz);
}

// kNormalBlock consecutive slots [b0, b0 + 16) of storage row sr, all taps
// inside the row's storage and on the same side of the window's seam; one
// vector lane a cell: the neighbourhood moments over the disc's taps, the
// eigenvectors, then the supported cells' layers.
void RollingTerrainMap::update_normals_block(int sr, int row, int b0, int /*first_col*/) noexcept {
  const std::size_t centre = window_.slot_index(b0, sr);
  if (block_empty(centre)) return;
  static_assert(kNormalBlock == kNormalLanes);
  alignas(64) float sum[10][kNormalBlock];
  block_moments(sr, row, b0, centre, sum);
  BlockNormals normals;
  lane_normals(sum, static_cast<float>(params_.normal_min_cells), normals);
  store_block_normals(centre, normals);
}

// No supported cell in the block: nothing to do.
bool RollingTerrainMap::block_empty(std::size_t centre) const noexcept {
  const float* w = mean_w_.data() + centre;
  int any = 0;
  for (int i = 0; i < kNormalBlock; ++i) any |= w[i] != 0.0f;
  return !any;
}

// Weight and first and second moments of the supported cells within the disc
// around each of the block's cells (offsets from the cell; z from its mean),
// copied from the lanes into plain arrays so that lane_normals vectorises.
void RollingTerrainMap::block_moments(int sr, int row, int b0, std::size_t centre,
                                      float (&sum)[10][kNormalBlock]) const noexcept {
  const float res = static_cast<float>(params_.resolution_m);
  const int nr = static_cast<int>(normal_half_width_.size() / 2);
  const int side = window_.side();
  const Lanes zc = load_lanes(mean_z_m_.data() + centre);
  Lanes cnt{}, sx{}, sy{}, sz{}, sxx{}, sxy{}, sxz{}, syy{}, syz{}, szz{};
  for (int dy = -nr; dy <= nr; ++dy) {
    if (static_cast<unsigned>(row + dy - window_.origin_row()) >= static_cast<unsigned>(side)) {
      continue;
    }
    const int w = normal_half_width_[static_cast<std::size_t>(dy + nr)];
    const std::size_t row_slot = window_.slot_index(b0, window_.wrap_near(sr + dy));
    const float* mw = mean_w_.data() + row_slot;
    const float* mx = mean_dx_m_.data() + row_slot;
    const float* my = mean_dy_m_.data() + row_slot;
    const float* mz = mean_z_m_.data() + row_slot;
    const float Y0 = static_cast<float>(dy) * res;
    for (int dx = -w; dx <= w; ++dx) {
      const Lanes wgt = load_lanes(mw + dx);
      const Lanes X = wgt * (static_cast<float>(dx) * res) + load_lanes(mx + dx);
      const Lanes Y = wgt * Y0 + load_lanes(my + dx);
      const Lanes Z = load_lanes(mz + dx) - wgt * zc;
      cnt += wgt;
      sx += X, sy += Y, sz += Z;
      sxx += X * X, sxy += X * Y, sxz += X * Z;
      syy += Y * Y, syz += Y * Z, szz += Z * Z;
    }
  }
  const Lanes* all[10] = {&cnt, &sx, &sy, &sz, &sxx, &sxy, &sxz, &syy, &syz, &szz};
  for (int k = 0; k < 10; ++k) std::memcpy(sum[k], all[k], sizeof(Lanes));
}

// Writes the supported cells' normal, slope, ascent yaw and elevation (NaN
// layers and the mean z where the neighbourhood is too small or degenerate).
void RollingTerrainMap::store_block_normals(std::size_t centre, const BlockNormals& n) noexcept {
  for (int i = 0; i < kNormalBlock; ++i) {
    const std::size_t s = centre + static_cast<std::size_t>(i);
    if (mean_w_[s] == 0.0f) continue;
    const float z = mean_z_m_[s];
    if (!n.good[i]) {
      normal_x_[s] = normal_y_[s] = normal_z_[s] = NAN;
      slope_rad_[s] = ascent_yaw_rad_[s] = NAN;
      elevation_m_[s] = z;
      continue;
    }
    normal_x_[s] = n.nx[i];
    normal_y_[s] = n.ny[i];
    normal_z_[s] = n.nz[i];
    slope_rad_[s] = n.slope[i];
    ascent_yaw_rad_[s] = n.yaw[i];
    elevation_m_[s] = z + (n.nx[i] * mean_dx_m_[s] + n.ny[i] * mean_dy_m_[s]) / n.nz[i];
  }
}

void RollingTerrainMap::update_terrain() noexcept {
  const float z0 = static_cast<float>(base_z_m_);
  const int side = window_.side();
  const int nr = static_cast<int>(normal_half_width_.size() / 2);
  const int nb = normal_blocks_;
  const bool all_dirty = 2 * nr + 1 >= side;
  // Means first, so every neighbourhood below sees this update's support; and
  // the blocks whose cells have a changed cell within the radius.
  int prev_sr = -1, prev_lo = -1, prev_hi = -1;
  for (std::size_t j = 0; j < ground_cells_; ++j) {
    const int sc = ground_sc_[j];
    const int sr = ground_sr_[j];
    const std::size_t s = window_.slot_index(sc, sr);
    const GroundSum& g = sum_[j];
    const float inv = 1.0f / static_cast<float>(g.n);
    mean_w_[s] = 1.0f;
    mean_dx_m_[s] = g.dx_m * inv;
    mean_dy_m_[s] = g.dy_m * inv;
    mean_z_m_[s] = g.z_m * inv + z0;
    if (all_dirty) continue;
    // Mark the blocks of this row within the radius; the rows within it are
    // looked up below (one store per cell instead of one per row of the disc).
    const int b_lo = window_.wrap_near(sc - nr) / kNormalBlock;
    const int b_hi = window_.wrap_near(sc + nr) / kNormalBlock;
    if (sr == prev_sr && b_lo == prev_lo && b_hi == prev_hi) continue;
    prev_sr = sr, prev_lo = b_lo, prev_hi = b_hi;
    std::uint32_t* flags =
        normal_dirty_.data() + static_cast<std::size_t>(sr) * static_cast<std::size_t>(nb);
    if (b_lo <= b_hi) {
      for (int b = b_lo; b <= b_hi; ++b) flags[b] = seq_;
    } else {
      for (int b = b_lo; b < nb; ++b) flags[b] = seq_;
      for (int b = 0; b <= b_hi; ++b) flags[b] = seq_;
    }
  }
  // Normals in storage order (row by row), not scan order: the neighbourhoods
  // of consecutive cells overlap, so the mean layers stream through the cache.
  const int first_col = window_.wrap(window_.origin_col());
  const int first_row = window_.wrap(window_.origin_row());
  const bool lanes_ok = nr <= 8 && side >= kNormalBlock + 2 * nr;
  parallel_range(static_cast<std::size_t>(side), 16, [&](std::size_t begin, std::size_t end) {
    for (std::size_t srow = begin; srow < end; ++srow) {
      const int sr = static_cast<int>(srow);
      const int row = window_.origin_row() + (sr - first_row + side) % side;
      // A block needs its normals if a changed cell within the radius marked
      // it in one of the rows within the radius.
      bool dirty[kMaxBlocks];
      for (int b = 0; b < nb; ++b) dirty[b] = all_dirty;
      if (!all_dirty) {
        for (int dr = -nr; dr <= nr; ++dr) {
          const std::uint32_t* flags =
              normal_dirty_.data() +
              static_cast<std::size_t>(window_.wrap_near(sr + dr)) * static_cast<std::size_t>(nb);
          for (int b = 0; b < nb; ++b) dirty[b] = dirty[b] || flags[b] == seq_;
        }
      }
      for (int b = 0; b < nb; ++b) {
        if (!dirty[b]) continue;
        const int b0 = b * kNormalBlock;
        const int b1 = std::min(b0 + kNormalBlock, side);
        // The 16-lane path needs every tap inside the storage row and no
        // window seam (the slots first_col - 1 | first_col) among them.
        const bool seam =
            first_col != 0 && b0 - nr <= first_col - 1 && first_col <= b0 + kNormalBlock - 1 + nr;
        if (lanes_ok && b0 - nr >= 0 && b0 + kNormalBlock + nr <= side && !seam) {
          update_normals_block(sr, row, b0, first_col);
          continue;
        }
        for (int sc = b0; sc < b1; ++sc) {
          if (mean_w_[window_.slot_index(sc, sr)] != 0.0f) {
            update_normal_cell(sr, row, sc, first_col);
          }
        }
      }
    }
  });
}

}  // namespace ramp::core
