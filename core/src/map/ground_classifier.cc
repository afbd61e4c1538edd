#include "ramp/core/map/ground_classifier.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace ramp::core {
namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr double kPi = std::numbers::pi;
// Ground band in a cell that also holds a tall object: range noise of the
// floor returns (HDL-64 / OS1: ~2 cm), not the object's base.
constexpr float kTallFloorBand = 0.05f;
// support_ of a cell supported as part of a genuine slope (above the gentle cone,
// with steep neighbours above and below).
constexpr std::uint8_t kSlopeSupport = 2;
// Empty cells a slope run may skip between supported cells (classifier cells).
constexpr int kRiseGap = 1;
// Largest group of supported cells checked as an island: 4 m^2 on 0.5 m cells,
// the top of the largest simulated boulder (1.8 m across). Larger groups (the
// ground around the robot, a far ring's arc) seed the reach envelope.
constexpr std::size_t kIslandMaxCells = 16;

// Per-point decision, branch-free and vectorised (gathers): the classes of
// neighbouring returns are close to random for the branch predictor (ground,
// wall foot, grass). Points with cell < 0 keep cls and get a NaN height.
void decide_points(const std::int32_t* __restrict point_cell, std::size_t n,
                   const float* __restrict z_m, const float* __restrict allowance,
                   const float* __restrict ref, const float* __restrict envelope,
                   const float* __restrict lift, float step, float band_lo, float band_hi,
                   PointClass* __restrict cls, float* __restrict height_m) noexcept {
  for (std::size_t i = 0; i < n; ++i) {
    const int cell = point_cell[i];
    const bool in = cell >= 0;
    const int k = in ? cell : 0;
    const float allow = allowance[k];
    const bool has_ground = allow >= 0.0f;
    const float h = z_m[i] - (has_ground ? ref[k] : envelope[k]);
    const bool ground = has_ground && h <= allow && h >= -step;
    const float above_rise = h - lift[k];
    const bool obstacle = above_rise >= band_lo && h <= band_hi;
    const PointClass c =
        ground ? PointClass::kGround : (obstacle ? PointClass::kObstacle : PointClass::kOther);
    height_m[i] = in ? h : NAN;  // no cell (dropped, or off the grid): no height
    cls[i] = in ? c : cls[i];
  }
}
}  // namespace

// Slope-limited lower envelopes in place by two chamfer passes (8-neighbourhood):
// g(c) = min over c' of g0(c') + slope * d(c, c'), for two grids at once (a at
// steps a1 / a2, b at b1 / b2). Each row first takes the finished neighbouring
// row (independent per cell: vectorised), then the serial sweep along the row;
// the two grids' sweeps interleave so their dependency chains overlap. Same
// minima of the same sums as the textbook one-loop pass, so bit-identical.
void lower_envelopes(float* a, float* b, int side, float a1, float a2, float b1,
                     float b2) noexcept {
  const auto n = static_cast<std::ptrdiff_t>(side);
  auto from_row = [n](float* __restrict row, const float* __restrict other, float d1, float d2) {
    row[0] = std::min(row[0], other[0] + d1);
    if (n > 1) row[0] = std::min(row[0], other[1] + d2);
    for (std::ptrdiff_t c = 1; c + 1 < n; ++c) {
      row[c] =
          std::min(std::min(row[c], other[c] + d1), std::min(other[c - 1] + d2, other[c + 1] + d2));
    }
    if (n > 1) row[n - 1] = std::min(std::min(row[n - 1], other[n - 1] + d1), other[n - 2] + d2);
  };
  for (std::ptrdiff_t r = 0; r < n; ++r) {
    float* ra = a + r * n;
    float* rb = b + r * n;
    if (r > 0) {
      from_row(ra, ra - n, a1, a2);
      from_row(rb, rb - n, b1, b2);
    }
    float va = ra[0], vb = rb[0];
    for (std::ptrdiff_t c = 1; c < n; ++c) {
      va = std::min(ra[c], va + a1);
      vb = std::min(rb[c], vb + b1);
      ra[c] = va;
      rb[c] = vb;
    }
  }
  for (std::ptrdiff_t r = n - 1; r >= 0; --r) {
    float* ra = a + r * n;
    float* rb = b + r * n;
    if (r + 1 < n) {
      from_row(ra, ra + n, a1, a2);
      from_row(rb, rb + n, b1, b2);
    }
    float va = ra[n - 1], vb = rb[n - 1];
    for (std::ptrdiff_t c = n - 2; c >= 0; --c) {
      va = std::min(ra[c], va + a1);
      vb = std::min(rb[c], vb + b1);
      ra[c] = va;
      rb[c] = vb;
    }
  }
}

GroundClassifier::GroundClassifier(const GroundClassifierParams& params, double extent_m,
                                   std::size_t max_points)
    : params_(params) {
  if (!(params.cell_size_m > 0.0) || !(extent_m > params.cell_size_m)) {
    throw std::invalid_argument("GroundClassifier: cell_size_m must be positive and < extent");
  }
  if (params.obstacle_max_height_m <= params.obstacle_min_height_m) {
    throw std::invalid_argument("GroundClassifier: obstacle band is empty (max <= min)");
  }
  side_ = static_cast<int>(std::ceil(extent_m / params.cell_size_m));
  cell_m_ = static_cast<float>(params.cell_size_m);
  inv_cell_m_ = 1.0f / cell_m_;
  slope_tan_ = static_cast<float>(std::tan(params.max_ground_slope_deg * kPi / 180.0));
  flat_tan_ = static_cast<float>(std::tan(params.flat_slope_deg * kPi / 180.0));
  island_tan_ = static_cast<float>(std::tan(params.island_slope_deg * kPi / 180.0));
  const auto cells = static_cast<std::size_t>(side_) * static_cast<std::size_t>(side_);
  stats_.assign(cells, CellStats{kInf, kInf, -kInf});
  ref_.assign(cells, kInf);
  envelope_.assign(cells, kInf);
  gentle_.assign(cells, kInf);
  support_.assign(cells, 0);
  island_.assign(cells, 0);
  groups_.assign(cells, {0, 0});
  seen_.assign(cells, 0);
  reach_.assign(cells, kInf);
  allowance_.assign(cells, -1.0f);
  lift_.assign(cells, 0.0f);
  point_cell_.assign(max_points, -1);
}

// The stages, each a pass over the points or the cells: cell statistics,
// reference heights, pits, the two envelopes, support, islands, each cell's
// ground allowance and lift, then the per-point decision.
void GroundClassifier::classify(const float* x_m, const float* y_m, const float* z_m, std::size_t n,
                                float centre_x_m, float centre_y_m, PointClass* cls,
                                float* height_m) noexcept {
  n = std::min(n, point_cell_.size());
  const float step = static_cast<float>(params_.max_step_height_m);
  const float d1 = slope_tan_ * cell_m_;
  const float d2 = d1 * 1.41421356f;
  cell_stats(x_m, y_m, z_m, n, centre_x_m, centre_y_m, cls, height_m);
  reference_heights(step);
  drop_pits(step, d2);
  // Two lower envelopes: the steep one (max_ground_slope_deg) and a gentle one
  // (flat_slope_deg). An object top far from visible ground passes the steep
  // cone (it grows 0.35 m a cell at 35 deg) but not the gentle one.
  std::copy(envelope_.begin(), envelope_.end(), gentle_.begin());
  const float g1 = flat_tan_ * cell_m_;
  lower_envelopes(envelope_.data(), gentle_.data(), side_, d1, d2, g1, g1 * 1.41421356f);
  mark_support(step);
  drop_islands(step);
  const float band_lo = static_cast<float>(params_.obstacle_min_height_m);
  ground_allowance(step, band_lo, d1, d2);
  unsupported_lift(step, d1);
  const float band_hi = static_cast<float>(params_.obstacle_max_height_m);
  decide_points(point_cell_.data(), n, z_m, allowance_.data(), ref_.data(), envelope_.data(),
                lift_.data(), step, band_lo, band_hi, cls, height_m);
}

// Two lowest and the highest return per cell; each point's cell in point_cell_
// (-1: invalid, or off the grid, which makes it kOther with no height).
void GroundClassifier::cell_stats(const float* x_m, const float* y_m, const float* z_m,
                                  std::size_t n, float centre_x_m, float centre_y_m,
                                  PointClass* cls, float* height_m) noexcept {
  std::fill(stats_.begin(), stats_.end(), CellStats{kInf, kInf, -kInf});
  const float half = 0.5f * static_cast<float>(side_) * cell_m_;
  const float x0 = centre_x_m - half;
  const float y0 = centre_y_m - half;
  const auto side_u = static_cast<unsigned>(side_);
  int run_cell = -1;
  CellStats st{kInf, kInf, -kInf};
  for (std::size_t i = 0; i < n; ++i) {
    point_cell_[i] = -1;
    if (cls[i] == PointClass::kInvalid) continue;
    const float fc = (x_m[i] - x0) * inv_cell_m_;
    const float fr = (y_m[i] - y0) * inv_cell_m_;
    const int c = static_cast<int>(std::floor(fc));
    const int r = static_cast<int>(std::floor(fr));
    if (static_cast<unsigned>(c) >= side_u || static_cast<unsigned>(r) >= side_u) {
      cls[i] = PointClass::kOther;
      height_m[i] = NAN;
      continue;
    }
    const int cell = r * side_ + c;
    point_cell_[i] = cell;
    // Consecutive returns mostly fall in the same cell: keep its statistics
    // in registers for the run (no store-to-load chain through memory).
    if (cell != run_cell) {
      if (run_cell >= 0) stats_[static_cast<std::size_t>(run_cell)] = st;
      run_cell = cell;
      st = stats_[static_cast<std::size_t>(cell)];
    }
    const float z = z_m[i];
    st.high = std::max(st.high, z);
    const float lo = std::min(st.low1, z);
    st.low2 = std::min(st.low2, std::max(st.low1, z));
    st.low1 = lo;
  }
  if (run_cell >= 0) stats_[static_cast<std::size_t>(run_cell)] = st;
}

// Reference height: ignore a lone return far under the rest of its cell.
void GroundClassifier::reference_heights(float step) noexcept {
  const std::size_t cells = ref_.size();
  for (std::size_t k = 0; k < cells; ++k) {
    const float l1 = stats_[k].low1;
    const float l2 = stats_[k].low2;
    ref_[k] = (l2 != kInf && l2 - l1 > step) ? l2 : l1;
  }
}

// Pits: a cell far below the second lowest of its neighbours holds only
// multipath ghosts; left in, it would drag the envelope down for metres.
// Leaves the references without pits in envelope_, the envelopes' start.
void GroundClassifier::drop_pits(float step, float d2) noexcept {
  std::copy(ref_.begin(), ref_.end(), envelope_.begin());
  for (int r = 1; r + 1 < side_; ++r) {
    for (int c = 1; c + 1 < side_; ++c) {
      const int k = r * side_ + c;
      const float v = ref_[k];
      if (v == kInf) continue;
      float m1 = kInf, m2 = kInf;
      for (int dr = -1; dr <= 1; ++dr) {
        for (int dc = -1; dc <= 1; ++dc) {
          if (dr == 0 && dc == 0) continue;
          const float u = ref_[k + dr * side_ + dc];
          if (u < m1) {
            m2 = m1;
            m1 = u;
          } else if (u < m2) {
            m2 = u;
          }
        }
      }
      const float m = m2 != kInf ? m2 : m1;
      if (m != kInf && v < m - step - d2) envelope_[k] = kInf;
    }
  }
  const std::size_t cells = ref_.size();
  for (std::size_t k = 0; k < cells; ++k) {
    if (envelope_[k] == kInf) ref_[k] = kInf;
  }
}

// Support: under the steep envelope, and either under the gentle one or on a
// genuine slope (a steeply supported neighbour above and one below it, as on
// a ramp; an object top is flat and an object flank has nothing above).
void GroundClassifier::mark_support(float step) noexcept {
  for (int r = 0; r < side_; ++r) {
    for (int c = 0; c < side_; ++c) {
      const int k = r * side_ + c;
      bool ok = steep(k, step);
      const bool on_slope = ok && ref_[k] > gentle_[k] + step;
      if (on_slope) {
        bool above = false, below = false;
        if (r > 0 && c > 0 && r + 1 < side_ && c + 1 < side_) {
          for (int dr = -1; dr <= 1; ++dr) {
            for (int dc = -1; dc <= 1; ++dc) {
              const int j = k + dr * side_ + dc;
              if (j == k || !steep(j, step)) continue;
              above = above || ref_[j] > ref_[k] + 0.5f * step;
              below = below || ref_[j] < ref_[k] - 0.5f * step;
            }
          }
        }
        ok = above && below;
      }
      support_[static_cast<std::size_t>(k)] = ok ? (on_slope ? kSlopeSupport : 1) : 0;
    }
  }
}

// Rise per cell along one axis (s: the stride, i the cell's index along the axis)
// where the supported cells on a line through k keep rising (or falling) over two
// steps: k between its nearest supported cells on either side (inside a ramp), or
// k, its nearest supported cell on one side and the next one beyond it (the foot
// or the crest of a ramp). Steps may skip up to kRiseGap empty cells: on a slope
// the rings of a 16-beam LiDAR are about a cell apart. The smaller of the two
// rates; 0 where the heights do not run one way.
float GroundClassifier::axis_rise(int k, int i, int s) const noexcept {
  auto next = [&](int from, int dir, float& rate) {  // nearest supported cell past `from`
    for (int d = 1; d <= kRiseGap + 1; ++d) {
      const int j = from + dir * d;
      if (j < 0 || j >= side_) return -1;
      const int cell = k + (j - i) * s;
      if (supported(cell)) {
        rate = (ref_[cell] - ref_[k + (from - i) * s]) / static_cast<float>(d);
        return j;
      }
    }
    return -1;
  };
  auto same_way = [](float a, float b) {
    return (a > 0.0f) == (b > 0.0f) ? std::min(std::fabs(a), std::fabs(b)) : 0.0f;
  };
  float best = 0.0f, lo1 = 0, lo2 = 0, hi1 = 0, hi2 = 0;
  const int l1 = next(i, -1, lo1);
  const int h1 = next(i, 1, hi1);
  if (l1 >= 0 && h1 >= 0) best = std::max(best, same_way(-lo1, hi1));
  if (h1 >= 0 && next(h1, 1, hi2) >= 0) best = std::max(best, same_way(hi1, hi2));
  if (l1 >= 0 && next(l1, -1, lo2) >= 0) best = std::max(best, same_way(lo1, lo2));
  return best;
}

// An inner supported cell (r, c) as seen from its 8 neighbours: whether it is an
// object's flank (a rise with nothing higher behind it, not a slope), and for a
// slope cell its rise to its highest (up8) / lowest (down8) neighbour under the
// steep envelope: the cells its slope support was judged by. The last ring seen
// on a slope is among them though unsupported (nothing seen above it), and it
// bounds the terrain in the cell below it as well as a supported one would.
bool GroundClassifier::object_flank(int k, bool slope_cell, float step, float& up8,
                                    float& down8) const noexcept {
  float lo = kInf;
  bool higher = false;
  for (int dr = -1; dr <= 1; ++dr) {
    for (int dc = -1; dc <= 1; ++dc) {
      const int j = k + dr * side_ + dc;
      if (j == k) continue;
      if (slope_cell && steep(j, step)) {
        up8 = std::max(up8, ref_[j] - ref_[k]);
        down8 = std::max(down8, ref_[k] - ref_[j]);
      }
      if (!supported(j)) continue;
      lo = std::min(lo, ref_[j]);
      higher = higher || ref_[j] > ref_[k] + 0.5f * step;
    }
  }
  return lo != kInf && ref_[k] - lo > step && !higher;
}

// Rise the slope may bring into a supported cell, not counted as obstacle height.
// In a cell supported as part of a slope, the references (lowest returns) lie
// anywhere in their cells, with rings about a cell apart, so neighbour differences
// underestimate the rise; the terrain in it stays below the cells uphill and above
// those downhill, which bound it (min of up8, down8). A cell next to such a slope
// cell (the foot or the crest of a ramp) may hold the slope's first or last
// stretch: up to its height difference to that cell. At most a cell's rise at the
// slope limit.
float GroundClassifier::slope_lift(int k, int r, int c, float rise, float slope_rise,
                                   float d1) const noexcept {
  const int nb[4] = {c > 0 ? k - 1 : -1, c + 1 < side_ ? k + 1 : -1, r > 0 ? k - side_ : -1,
                     r + 1 < side_ ? k + side_ : -1};
  for (int j : nb) {
    if (j >= 0 && support_[static_cast<std::size_t>(j)] == kSlopeSupport) {
      slope_rise = std::max(slope_rise, std::fabs(ref_[j] - ref_[k]));
    }
  }
  return std::max(rise, std::min(slope_rise, d1));
}

// Supported cells and their tolerance: a step plus the terrain's rise across a
// cell (allowance_; -1 where unsupported or an object's flank), and the lift.
void GroundClassifier::ground_allowance(float step, float band_lo, float d1, float d2) noexcept {
  for (int r = 0; r < side_; ++r) {
    for (int c = 0; c < side_; ++c) {
      const int k = r * side_ + c;
      if (!supported(k)) {
        allowance_[k] = -1.0f;
        continue;
      }
      float up8 = 0.0f, down8 = 0.0f;
      const bool slope_cell = support_[static_cast<std::size_t>(k)] == kSlopeSupport;
      if (r > 0 && c > 0 && r + 1 < side_ && c + 1 < side_ &&
          object_flank(k, slope_cell, step, up8, down8)) {
        allowance_[k] = -1.0f;
        continue;
      }
      // Terrain rise across one cell: the reference is the cell's lowest return, so on
      // a slope the far side of the cell lies up to a cell's rise higher (0.29 m at
      // 30 deg on 0.5 m cells: inside the obstacle band). Along each axis the cell is
      // on a slope where the supported cells on a line through it keep rising (or
      // falling) over two steps (axis_rise). A curb's top and an object's flank have
      // a flat neighbour, or none supported, on the far side, so they get no rise. A
      // slope diagonal to the grid rises along both axes across the cell.
      const float rise_x = std::min(axis_rise(k, c, 1), d1);
      const float rise_y = std::min(axis_rise(k, r, side_), d1);
      const float rise = std::min(rise_x + rise_y, d2);
      const float slope_rise = slope_cell ? std::min(up8, down8) : 0.0f;
      // A cell that also holds something tall (wall, trunk, car side): only the
      // returns hugging its floor are ground; the base of the object is not.
      const bool tall = stats_[static_cast<std::size_t>(k)].high - ref_[k] > band_lo + rise;
      allowance_[k] = tall ? kTallFloorBand : step + rise;
      lift_[k] = slope_lift(k, r, c, rise, slope_rise, d1);
    }
  }
}

// An unsupported cell measures its returns' height above the steep envelope, the
// highest ground the slope limit allows at the cell. Where the cell's own lowest
// return is within that limit (the last ring seen on a slope, whose neighbour
// uphill is out of sight, or the ring below it), the ground may rise on across the
// cell: its far side lies up to a cell's rise at the slope limit higher, and on a
// 30 deg slope that rise (0.29 m on 0.5 m cells) alone reaches the obstacle band.
void GroundClassifier::unsupported_lift(float step, float d1) noexcept {
  const std::size_t cells = ref_.size();
  for (std::size_t k = 0; k < cells; ++k) {
    if (allowance_[k] < 0.0f) lift_[k] = steep(static_cast<int>(k), step) ? d1 : 0.0f;
  }
}

// Groups of supported cells (a gap of up to kRiseGap empty cells joins them, as
// on a slope seen by a 16-beam LiDAR). A small group is an island: its support
// came from the gentle cone across unseen space, which at 15 deg lets a rock top
// 1 m up count as ground 3.7 m past the last ground seen. It keeps its support
// only if its lowest cell is within a step of the envelope from the large groups
// at island_slope_deg; otherwise it is left unsupported (unknown, or an obstacle
// by its height above the steep envelope).
std::size_t GroundClassifier::group_from(int start, std::size_t tail) noexcept {
  std::size_t head = tail;
  island_[tail++] = start;
  seen_[static_cast<std::size_t>(start)] = 1;
  constexpr int reach = kRiseGap + 1;
  while (head < tail) {
    const int k = island_[head++];
    const int r = k / side_, c = k % side_;
    for (int rr = std::max(0, r - reach); rr <= std::min(side_ - 1, r + reach); ++rr) {
      for (int cc = std::max(0, c - reach); cc <= std::min(side_ - 1, c + reach); ++cc) {
        const auto j = static_cast<std::size_t>(rr * side_ + cc);
        if (seen_[j] || support_[j] == 0) continue;
        seen_[j] = 1;
        island_[tail++] = static_cast<std::int32_t>(j);
      }
    }
  }
  return tail;
}

void GroundClassifier::drop_islands(float step) noexcept {
  const auto cells = static_cast<int>(support_.size());
  // The groups, one after another in island_; the small ones' ranges in groups_.
  // The large groups seed the reach envelope.
  std::fill(seen_.begin(), seen_.end(), std::uint8_t{0});
  std::fill(reach_.begin(), reach_.end(), kInf);
  std::size_t tail = 0, n_small = 0;
  for (int k = 0; k < cells; ++k) {
    if (seen_[static_cast<std::size_t>(k)] || support_[static_cast<std::size_t>(k)] == 0) continue;
    const std::size_t begin = tail;
    tail = group_from(k, begin);
    if (tail - begin <= kIslandMaxCells) {
      groups_[n_small++] = {static_cast<std::int32_t>(begin), static_cast<std::int32_t>(tail)};
      continue;
    }
    for (std::size_t i = begin; i < tail; ++i) {
      const auto j = static_cast<std::size_t>(island_[i]);
      reach_[j] = ref_[j];
    }
  }
  if (n_small == 0) return;
  const float i1 = island_tan_ * cell_m_;
  // The same passes as the two envelopes, on one grid (the second is the same one).
  lower_envelopes(reach_.data(), reach_.data(), side_, i1, i1 * 1.41421356f, i1, i1 * 1.41421356f);
  // Each island against the reach envelope.
  for (std::size_t g = 0; g < n_small; ++g) {
    const auto begin = static_cast<std::size_t>(groups_[g].first);
    const auto end = static_cast<std::size_t>(groups_[g].second);
    float excess = kInf;  // lowest height of the island above the reach envelope
    for (std::size_t i = begin; i < end; ++i) {
      const auto j = static_cast<std::size_t>(island_[i]);
      excess = std::min(excess, ref_[j] - reach_[j]);
    }
    if (excess <= step) continue;  // no large group: reach is +inf, excess -inf
    for (std::size_t i = begin; i < end; ++i) support_[static_cast<std::size_t>(island_[i])] = 0;
  }
}

}  // namespace ramp::core
