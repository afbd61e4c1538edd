#include "ramp/core/plan/planner_map.hpp"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <new>
#include <numbers>

namespace ramp::core {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDegToRad = kPi / 180.0;

std::uint32_t unknown_code(UnknownSpace mode) noexcept {
  switch (mode) {
    case UnknownSpace::kFree:
      return static_cast<std::uint32_t>(CellKind::kKnown);
    case UnknownSpace::kImpenetrable:
      return static_cast<std::uint32_t>(CellKind::kBlocked);
    case UnknownSpace::kCosted:
      break;
  }
  return static_cast<std::uint32_t>(CellKind::kUnknown);
}

// Ascent yaw folded into [0, 2 pi) and quantised to 10 bits.
std::uint32_t yaw_code(float ascent_yaw_rad) noexcept {
  double a = std::fmod(static_cast<double>(ascent_yaw_rad), 2.0 * kPi);
  if (a < 0.0) a += 2.0 * kPi;
  const auto q = static_cast<std::uint32_t>(std::lround(a / (2.0 * kPi) * 1024.0)) & 0x3FFu;
  return q << kCellYawShift;
}

// The deviation from the ascent (or descent) below which a heading climbs at
// least xi_min along the way, tan(xi) cos(dev) >= tan(xi_min), in 6 bits.
std::uint32_t climb_code(float slope_rad, float turn_slope_rad) noexcept {
  const double ratio = std::tan(static_cast<double>(turn_slope_rad)) /
                       std::max(std::tan(static_cast<double>(slope_rad)), 1e-9);
  const double dev_c = std::acos(std::clamp(ratio, 0.0, 1.0));
  const auto q = static_cast<std::uint32_t>(std::lround(dev_c / kCellClimbUnitRad));
  return std::min(q, kCellClimbMax) << kCellClimbShift;
}

}  // namespace

void PlannerMap::reserve(int width, int height) {
  const std::size_t n = static_cast<std::size_t>(width + 2) * static_cast<std::size_t>(height + 2);
  cells_.reserve(n);
  row_distance_.reserve(n);
  row_blocked_.reserve(static_cast<std::size_t>(height + 2));
}

bool PlannerMap::build(const TerrainMap& map, const PlannerParams& planner,
                       const RiskParams& risk) noexcept {
  const std::size_t n = static_cast<std::size_t>(map.width) * static_cast<std::size_t>(map.height);
  if (map.width <= 0 || map.height <= 0 || !(map.resolution_m > 0.0) ||
      !std::isfinite(map.origin_x_m) || !std::isfinite(map.origin_y_m) || map.state.size() != n) {
    return false;
  }
  // The kernel indexes the padded grid with 32-bit offsets (cell_at: one
  // 16-lane gather, not two of 8).
  const std::size_t padded_cells =
      (static_cast<std::size_t>(map.width) + 2) * (static_cast<std::size_t>(map.height) + 2);
  if (padded_cells > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
    return false;
  }
  padded_width_ = map.width + 2;
  padded_height_ = map.height + 2;
  origin_x_m_ = map.origin_x_m;
  origin_y_m_ = map.origin_y_m;
  resolution_m_ = map.resolution_m;
  const std::size_t padded =
      static_cast<std::size_t>(padded_width_) * static_cast<std::size_t>(padded_height_);
  try {
    cells_.resize(padded);  // no allocation while padded <= capacity
    row_distance_.resize(padded);
    row_blocked_.resize(static_cast<std::size_t>(padded_height_));
  } catch (const std::bad_alloc&) {
    return false;
  }
  const int grow = static_cast<int>(
      std::floor(planner.footprint_radius_m / map.resolution_m + 1e-6));  // 0.3 / 0.1 is 2.999...
  // The corner circles need distances up to their radius; one cell more tells
  // "just outside" from "far" (the cap). 12 bits hold radii up to 62 cells; the
  // schema's limits (2 m on cells of at least 0.05 m) give at most 40.
  const int corner =
      planner.footprint_corner_radius_m > 0.0
          ? static_cast<int>(std::ceil(planner.footprint_corner_radius_m / map.resolution_m - 1e-6))
          : -1;
  const std::uint32_t cap =
      corner >= 0 ? std::min<std::uint32_t>(kCellDistMax,
                                            static_cast<std::uint32_t>((corner + 1) * (corner + 1)))
                  : 0u;
  const int search = std::max(grow, corner + 1);
  // Rows are independent in each phase: run them on the caller's TBB arena.
  tbb::parallel_for(tbb::blocked_range<int>(0, padded_height_, 16),
                    [&](const tbb::blocked_range<int>& rows) {
                      for (int r = rows.begin(); r < rows.end(); ++r) {
                        pack_row(map, planner, risk, r, cap);
                        if (search > 0) row_distances(r, search);
                      }
                    });
  if (search > 0) {
    tbb::parallel_for(tbb::blocked_range<int>(0, padded_height_, 16),
                      [&](const tbb::blocked_range<int>& rows) {
                        for (int r = rows.begin(); r < rows.end(); ++r) {
                          grow_row(r, search, grow, cap);
                        }
                      });
  }
  return true;
}

void PlannerMap::pack_row(const TerrainMap& map, const PlannerParams& planner,
                          const RiskParams& risk, int padded_row, std::uint32_t dist_cap) noexcept {
  // Every cell starts "far" from blocked cells; grow_row lowers the near ones.
  const std::uint32_t far = dist_cap << kCellDistShift;
  const std::uint32_t outside = unknown_code(planner.unknown_space) | far;
  std::uint32_t* out = cells_.data() + static_cast<std::size_t>(padded_row) * padded_width_;
  if (padded_row == 0 || padded_row == padded_height_ - 1) {
    for (int c = 0; c < padded_width_; ++c) out[c] = outside;
    return;
  }
  const int row = padded_row - 1;
  const std::size_t n = map.state.size();
  const bool has_slope = map.slope_rad.size() == n;
  const bool has_yaw = map.ascent_yaw_rad.size() == n;
  const bool has_hidden = map.hidden.size() == n && planner.unknown_space == UnknownSpace::kCosted;
  const bool risk_on = planner.risk_constraints;
  const float max_slope = static_cast<float>(risk.max_slope_deg * kDegToRad);
  const float turn_slope = static_cast<float>(risk.turn_slope_min_deg * kDegToRad);
  out[0] = outside;
  out[padded_width_ - 1] = outside;
  ++out;
  for (int col = 0; col < map.width; ++col) {
    const std::size_t i = map.index(col, row);
    std::uint32_t code = 0;
    switch (map.state[i]) {
      case CellState::kFree:
        code = static_cast<std::uint32_t>(CellKind::kKnown);
        break;
      case CellState::kOccupied:
        code = static_cast<std::uint32_t>(CellKind::kBlocked);
        break;
      default:
        code = outside;
        if (has_hidden && map.hidden[i] != 0) code |= kCellHiddenBit;
        break;
    }
    // NaN slope = no ground support: the slope constraints have nothing to test.
    const float slope = has_slope ? map.slope_rad[i] : NAN;
    // The slope bit and the ascent go in for every pipeline (braking down a
    // slope is the platform's limit); the heading rule reads them only with
    // the risk constraints (KernelConfig::heading_rules).
    if (code != static_cast<std::uint32_t>(CellKind::kBlocked) && std::isfinite(slope)) {
      if (risk_on && slope > max_slope) {
        code = static_cast<std::uint32_t>(CellKind::kTooSteep);
      } else if (slope >= turn_slope && has_yaw && std::isfinite(map.ascent_yaw_rad[i])) {
        code |= kCellHeadingBit | yaw_code(map.ascent_yaw_rad[i]) | climb_code(slope, turn_slope);
      }
    }
    out[col] = code | far;
  }
}

// Exact Euclidean dilation of the blocked cells by r cells, in two separable
// phases: the squared distance to the nearest blocked cell within r in the
// same row, then per cell the minimum over rows within r of dx^2 + dy^2.
// Every inner loop runs along a row without dependencies, so it vectorises.
void PlannerMap::row_distances(int row, int r) noexcept {
  const int w = padded_width_;
  const std::int32_t far = 2 * (r + 1) * (r + 1);
  const auto blocked = static_cast<std::uint32_t>(CellKind::kBlocked);
  const std::uint32_t* c = cells_.data() + static_cast<std::size_t>(row) * w;
  std::int32_t* d = row_distance_.data() + static_cast<std::size_t>(row) * w;
  std::int32_t any = 0;
  for (int col = 0; col < w; ++col) {
    const bool b = (c[col] & kCellKindMask) == blocked;
    d[col] = b ? 0 : far;
    any |= b ? 1 : 0;
  }
  row_blocked_[row] = static_cast<std::uint8_t>(any);
  if (any == 0) return;  // most rows of a sparse obstacle map
  for (int dx = 1; dx <= r; ++dx) {
    const std::int32_t dx2 = dx * dx;
    for (int col = dx; col < w; ++col) {  // a blocked cell dx to the left
      d[col] = (c[col - dx] & kCellKindMask) == blocked ? std::min(d[col], dx2) : d[col];
    }
    for (int col = 0; col + dx < w; ++col) {  // a blocked cell dx to the right
      d[col] = (c[col + dx] & kCellKindMask) == blocked ? std::min(d[col], dx2) : d[col];
    }
  }
}

void PlannerMap::grow_row(int row, int search, int grow, std::uint32_t dist_cap) noexcept {
  const int w = padded_width_, h = padded_height_;
  const std::int32_t grow2 = grow > 0 ? grow * grow : -1;
  const auto blocked = static_cast<std::uint32_t>(CellKind::kBlocked);
  const auto cap = static_cast<std::int32_t>(dist_cap);
  const std::uint32_t keep = ~(kCellDistMax << kCellDistShift);
  const int lo = std::max(0, row - search), hi = std::min(h - 1, row + search);
  bool near = false;
  for (int other = lo; other <= hi; ++other) near = near || row_blocked_[other] != 0;
  if (!near) return;
  std::uint32_t* c = cells_.data() + static_cast<std::size_t>(row) * w;
  constexpr int kChunk = 256;
  std::int32_t best[kChunk];
  for (int c0 = 0; c0 < w; c0 += kChunk) {
    const int len = std::min(kChunk, w - c0);
    for (int i = 0; i < len; ++i) best[i] = 2 * (search + 1) * (search + 1);
    for (int other = lo; other <= hi; ++other) {
      const std::int32_t dy2 = (other - row) * (other - row);
      const std::int32_t* d = row_distance_.data() + static_cast<std::size_t>(other) * w + c0;
      for (int i = 0; i < len; ++i) best[i] = std::min(best[i], d[i] + dy2);
    }
    for (int i = 0; i < len; ++i) {
      const std::uint32_t code = best[i] <= grow2 ? blocked : c[c0 + i];
      const auto dist = static_cast<std::uint32_t>(std::min(best[i], cap));
      c[c0 + i] = (code & keep) | (dist << kCellDistShift);
    }
  }
}

}  // namespace ramp::core
