#include "ramp/core/plan/planner_map.hpp"

#include <algorithm>
#include <cmath>
#include <new>

namespace ramp::core {
namespace {

constexpr double kPi = 3.14159265358979323846;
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

// Ascent yaw folded into [0, pi) and quantised to 16 bits.
std::uint32_t yaw_code(float ascent_yaw_rad) noexcept {
  double a = std::fmod(static_cast<double>(ascent_yaw_rad), kPi);
  if (a < 0.0) a += kPi;
  const auto q = static_cast<std::uint32_t>(std::lround(a / kPi * 65536.0)) & 0xFFFFu;
  return q << kCellYawShift;
}

}  // namespace

void PlannerMap::reserve(int width, int height) {
  const std::size_t n = static_cast<std::size_t>(width + 2) * static_cast<std::size_t>(height + 2);
  cells_.reserve(n);
  row_distance_.reserve(n);
  best_.reserve(static_cast<std::size_t>(width + 2));
}

bool PlannerMap::build(const TerrainMap& map, const PlannerParams& planner,
                       const RiskParams& risk) noexcept {
  const std::size_t n = static_cast<std::size_t>(map.width) * static_cast<std::size_t>(map.height);
  if (map.width <= 0 || map.height <= 0 || !(map.resolution_m > 0.0) ||
      !std::isfinite(map.origin_x_m) || !std::isfinite(map.origin_y_m) ||
      map.state.size() != n) {
    return false;
  }
  const bool has_slope = map.slope_rad.size() == n;
  const bool has_yaw = map.ascent_yaw_rad.size() == n;
  padded_width_ = map.width + 2;
  padded_height_ = map.height + 2;
  origin_x_m_ = map.origin_x_m;
  origin_y_m_ = map.origin_y_m;
  resolution_m_ = map.resolution_m;
  const std::size_t padded =
      static_cast<std::size_t>(padded_width_) * static_cast<std::size_t>(padded_height_);
  const std::uint32_t outside = unknown_code(planner.unknown_space);
  try {
    cells_.assign(padded, outside);  // no allocation while padded <= capacity
    row_distance_.resize(padded);
    best_.resize(static_cast<std::size_t>(padded_width_));
  } catch (const std::bad_alloc&) {
    return false;
  }

  const bool risk_on = planner.risk_constraints;
  const float max_slope = static_cast<float>(risk.max_slope_deg * kDegToRad);
  const float turn_slope = static_cast<float>(risk.turn_slope_min_deg * kDegToRad);
  for (int row = 0; row < map.height; ++row) {
    std::uint32_t* out = cells_.data() + static_cast<std::size_t>(row + 1) * padded_width_ + 1;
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
          break;
      }
      // NaN slope = no ground support: the slope constraints have nothing to test.
      const float slope = has_slope ? map.slope_rad[i] : NAN;
      if (risk_on && code != static_cast<std::uint32_t>(CellKind::kBlocked) &&
          std::isfinite(slope)) {
        if (slope > max_slope) {
          code = static_cast<std::uint32_t>(CellKind::kTooSteep);
        } else if (slope >= turn_slope && has_yaw && std::isfinite(map.ascent_yaw_rad[i])) {
          code |= kCellHeadingBit | yaw_code(map.ascent_yaw_rad[i]);
        }
      }
      out[col] = code;
    }
  }
  const int radius_cells = static_cast<int>(
      std::floor(planner.footprint_radius_m / map.resolution_m + 1e-6));  // 0.3 / 0.1 is 2.999...
  if (radius_cells > 0) grow_blocked(radius_cells);
  return true;
}

// Exact Euclidean dilation of the blocked cells by r cells: first the
// horizontal distance to the nearest blocked cell in each row (two scans),
// then per cell the minimum over rows within r of dx^2 + dy^2. The inner
// loops run along a row, so they vectorise.
void PlannerMap::grow_blocked(int r) noexcept {
  const int w = padded_width_, h = padded_height_;
  const std::int32_t far = (r + 1) * (r + 1) + 1;
  const auto blocked = static_cast<std::uint32_t>(CellKind::kBlocked);
  for (int row = 0; row < h; ++row) {
    const std::uint32_t* c = cells_.data() + static_cast<std::size_t>(row) * w;
    std::int32_t* d = row_distance_.data() + static_cast<std::size_t>(row) * w;
    std::int32_t run = r + 1;  // columns since the last blocked cell, capped
    for (int col = 0; col < w; ++col) {
      run = (c[col] & kCellKindMask) == blocked ? 0 : std::min(run + 1, r + 1);
      d[col] = run;
    }
    run = r + 1;
    for (int col = w - 1; col >= 0; --col) {
      run = (c[col] & kCellKindMask) == blocked ? 0 : std::min(run + 1, r + 1);
      d[col] = std::min(d[col], run);
    }
    for (int col = 0; col < w; ++col) d[col] = d[col] > r ? far : d[col] * d[col];
  }
  const std::int32_t r2 = r * r;
  for (int row = 0; row < h; ++row) {
    std::int32_t* best = best_.data();
    for (int col = 0; col < w; ++col) best[col] = far;
    const int lo = std::max(0, row - r), hi = std::min(h - 1, row + r);
    for (int other = lo; other <= hi; ++other) {
      const std::int32_t dy2 = (other - row) * (other - row);
      const std::int32_t* d = row_distance_.data() + static_cast<std::size_t>(other) * w;
      for (int col = 0; col < w; ++col) best[col] = std::min(best[col], d[col] + dy2);
    }
    std::uint32_t* c = cells_.data() + static_cast<std::size_t>(row) * w;
    for (int col = 0; col < w; ++col) c[col] = best[col] <= r2 ? blocked : c[col];
  }
}

}  // namespace ramp::core
