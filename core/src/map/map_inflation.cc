// Ground point inflation (the paper's free space) and obstacle marking.
#include <algorithm>
#include <cmath>

#include "ramp/core/map/rolling_terrain_map.hpp"

namespace ramp::core {

// Bins every valid return into its global cell, marks the obstacle ones
// occupied and gathers the ground ones per cell (first touch this update resets
// the sums, so nothing is cleared up front).
void RollingTerrainMap::accumulate_ground(std::size_t n) noexcept {
  ground_cells_ = 0;
  point_slots(n);
  mark_and_sum(n);
}

// Pass 1, branch-free (vectorised): every point's slot (kOutside: invalid or
// off the window) and the class counts.
void RollingTerrainMap::point_slots(std::size_t n) noexcept {
  const float inv_res = static_cast<float>(1.0 / params_.resolution_m);
  std::uint64_t out = 0, ground = 0, obstacle = 0, other = 0;
  // Window bounds and slots relative to the base cell: no modulo per point.
  const int lc_lo = window_.origin_col() - base_col_;
  const int lr_lo = window_.origin_row() - base_row_;
  const auto side_u = static_cast<unsigned>(window_.side());
  const int base_sc = window_.wrap(base_col_);
  const int base_sr = window_.wrap(base_row_);
  const int side = window_.side();
  const PointClass* cls = cls_.data();
  const float* px = px_.data();
  const float* py = py_.data();
  std::uint32_t* pslot = pslot_.data();
  for (std::size_t i = 0; i < n; ++i) {
    const PointClass c = cls[i];
    const bool valid = c != PointClass::kInvalid;
    ground += c == PointClass::kGround;
    obstacle += c == PointClass::kObstacle;
    other += c == PointClass::kOther;
    const int lc = static_cast<int>(std::floor(px[i] * inv_res));
    const int lr = static_cast<int>(std::floor(py[i] * inv_res));
    const bool inside =
        (static_cast<unsigned>(lc - lc_lo) < side_u) & (static_cast<unsigned>(lr - lr_lo) < side_u);
    out += valid & !inside;
    int sc = base_sc + lc;
    sc = sc < 0 ? sc + side : (sc >= side ? sc - side : sc);
    int sr = base_sr + lr;
    sr = sr < 0 ? sr + side : (sr >= side ? sr - side : sr);
    const auto slot = static_cast<std::uint32_t>(sr) * static_cast<std::uint32_t>(side) +
                      static_cast<std::uint32_t>(sc);
    pslot[i] = (valid && inside) ? slot : kOutside;
  }
  counters_.points_out_of_map += out;
  counters_.points_ground += ground;
  counters_.points_obstacle += obstacle;
  counters_.points_other += other;
}

// The id of slot s's ground cell this update (lc, lr: the cell relative to the
// base cell, whose storage column and row are base_sc, base_sr); the first
// touch gives it an id and empty sums.
std::uint32_t RollingTerrainMap::ground_cell_id(std::size_t s, int lc, int lr, int base_sc,
                                                int base_sr) noexcept {
  std::uint64_t& tag = cell_tag_[s];
  if (static_cast<std::uint32_t>(tag >> 32) != seq_) {
    tag = (static_cast<std::uint64_t>(seq_) << 32) | ground_cells_;
    sum_[ground_cells_] = GroundSum{0, 0.0f, 0.0f, 0.0f};
    ground_col_[ground_cells_] = base_col_ + lc;
    ground_row_[ground_cells_] = base_row_ + lr;
    ground_sc_[ground_cells_] = window_.wrap_near(base_sc + lc);
    ground_sr_[ground_cells_] = window_.wrap_near(base_sr + lr);
    ++ground_cells_;
  }
  return static_cast<std::uint32_t>(tag);
}

// Pass 2: obstacle returns mark their cell occupied (wins over free in
// memory; both methods), the ground returns go into their cells' sums.
void RollingTerrainMap::mark_and_sum(std::size_t n) noexcept {
  const float inv_res = static_cast<float>(1.0 / params_.resolution_m);
  const float res = static_cast<float>(params_.resolution_m);
  const PointClass* cls = cls_.data();
  const float* px = px_.data();
  const float* py = py_.data();
  const std::uint32_t* pslot = pslot_.data();
  std::uint32_t* occ_seq = occ_seq_.data();
  const int base_sc = window_.wrap(base_col_);
  const int base_sr = window_.wrap(base_row_);
  std::size_t run_slot = kOutside;
  std::uint32_t run_id = 0;
  float run_cx = 0.0f, run_cy = 0.0f;
  GroundSum run{0, 0.0f, 0.0f, 0.0f};
  auto flush = [&] {
    if (run.n == 0) return;
    GroundSum& g = sum_[run_id];
    g.n += run.n;
    g.dx_m += run.dx_m;
    g.dy_m += run.dy_m;
    g.z_m += run.z_m;
    run = GroundSum{0, 0.0f, 0.0f, 0.0f};
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (pslot[i] == kOutside) continue;
    const std::size_t s = pslot[i];
    if (cls[i] == PointClass::kObstacle) {
      occ_seq[s] = seq_;
      continue;
    }
    if (cls[i] != PointClass::kGround) continue;
    // Consecutive ground returns often share a cell: sum the run in
    // registers and add it once.
    if (s != run_slot) {
      flush();
      const int lc = static_cast<int>(std::floor(px[i] * inv_res));
      const int lr = static_cast<int>(std::floor(py[i] * inv_res));
      run_slot = s;
      run_id = ground_cell_id(s, lc, lr, base_sc, base_sr);
      run_cx = (static_cast<float>(lc) + 0.5f) * res;
      run_cy = (static_cast<float>(lr) + 0.5f) * res;
    }
    run.dx_m += px[i] - run_cx;
    run.dy_m += py[i] - run_cy;
    run.z_m += pz_[i];
    ++run.n;
  }
  flush();
}

// Known free = union of discs around ground cells. Each distinct cell is
// stamped once however many returns it holds: that is what makes inflation
// cheap next to raytracing (work ~ ground cells x disc, not rays x length).
void RollingTerrainMap::inflate_ground() noexcept {
  const int R = inflate_radius_cells_;
  const int col0 = window_.origin_col();
  const int row0 = window_.origin_row();
  const int last = window_.side() - 1;
  std::uint32_t* free_seq = free_seq_.data();
  for (std::size_t j = 0; j < ground_cells_; ++j) {
    const int col = ground_col_[j];
    const int row = ground_row_[j];
    const int sc = ground_sc_[j];
    const int sr = ground_sr_[j];
    const int dy_lo = std::max(-R, row0 - row);
    const int dy_hi = std::min(R, row0 + last - row);
    for (int dy = dy_lo; dy <= dy_hi; ++dy) {
      const int w = inflate_half_width_[static_cast<std::size_t>(dy + R)];
      const int dx_lo = std::max(-w, col0 - col);
      const int dx_hi = std::min(w, col0 + last - col);
      std::uint32_t* slot_row = free_seq + window_.slot_index(0, window_.wrap_near(sr + dy));
      for (int dx = dx_lo; dx <= dx_hi; ++dx) slot_row[window_.wrap_near(sc + dx)] = seq_;
    }
  }
}

}  // namespace ramp::core
