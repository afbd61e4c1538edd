// The planner's own copy of the terrain: one packed 32-bit record per cell,
// with a one-cell border so that a rollout clamps its cell coordinates into
// the padded grid instead of testing bounds (the border reads as "outside").
//
// Record layout (everything a rollout step needs in one gather):
//   bits 0-1   CellKind, already resolved for the unknown-space mode and the
//              slope limit lambda1
//   bit 2      on a slope: xi_min <= slope (<= lambda1 with the risk constraints,
//              which then constrain the heading there) and the ascent direction
//              is known
//   bits 3-14  with corner circles on (PlannerParams::footprint_corner_radius_m):
//              squared distance, in cells^2, from the cell's centre to the nearest
//              blocked cell's centre, capped just past the corner radius
//   bit 15     hidden: unknown and in the sensor's shadow (TerrainMap::hidden),
//              where unknown space is costed
//   bits 16-31 ascent yaw modulo 2 pi, in units of 2 pi / 65536 (the heading
//              constraint folds it by pi, the braking limit tells descent)
#pragma once

#include <cstdint>
#include <numbers>
#include <vector>

#include "ramp/core/plan/planner_params.hpp"
#include "ramp/core/terrain_map.hpp"

namespace ramp::core {

enum class CellKind : std::uint32_t {
  kKnown = 0,    // free (or unknown when unknown space counts as free)
  kUnknown = 1,  // unknown and costed by the objective
  kBlocked = 2,  // occupied, or unknown when unknown space is impenetrable
  kTooSteep = 3  // slope above lambda1 (risk constraints on)
};

inline constexpr std::uint32_t kCellKindMask = 0x3u;
inline constexpr std::uint32_t kCellHeadingBit = 0x4u;
inline constexpr int kCellDistShift = 3;
inline constexpr std::uint32_t kCellDistMax = 0xFFFu;  // 12 bits
inline constexpr std::uint32_t kCellHiddenBit = 0x8000u;
// Heading cells: the ascent yaw in 10 bits (0.35 deg) and, below it in 6 bits,
// the climbing deviation dev_c = acos(tan xi_min / tan xi) (1.4 deg): a
// heading further than that from the ascent or descent climbs less steeply
// than xi_min along the robot's way (the rule's "climb" reading, RiskParams).
inline constexpr int kCellClimbShift = 16;
inline constexpr std::uint32_t kCellClimbMax = 0x3Fu;
inline constexpr float kCellClimbUnitRad = 0.5f * std::numbers::pi_v<float> / 63.0f;
inline constexpr int kCellYawShift = 22;
inline constexpr float kCellYawUnitRad = 2.0f * std::numbers::pi_v<float> / 1024.0f;

class PlannerMap {
 public:
  // Sizes the storage for maps up to width x height cells. Allocates.
  void reserve(int width, int height);

  // Packs the snapshot and grows blocked cells by PlannerParams::footprint_radius_m
  // (the rollouts check the robot's centre against them) and, with corner circles
  // on, records each cell's distance to the nearest blocked cell (the rollouts
  // check the four corner circles against it). Allocates only when the map
  // has more cells than any before (so not at all after reserve() or the first
  // cycle); returns false when that allocation fails or the snapshot is malformed.
  // Runs its rows with tbb::parallel_for: call it inside the planner's arena.
  [[nodiscard]] bool build(const TerrainMap& map, const PlannerParams& planner,
                           const RiskParams& risk) noexcept;

  // Padded grid: (width + 2) x (height + 2); padded cell (c + 1, r + 1) is map cell (c, r).
  [[nodiscard]] const std::uint32_t* cells() const noexcept { return cells_.data(); }
  [[nodiscard]] int padded_width() const noexcept { return padded_width_; }
  [[nodiscard]] int padded_height() const noexcept { return padded_height_; }
  [[nodiscard]] double origin_x_m() const noexcept { return origin_x_m_; }
  [[nodiscard]] double origin_y_m() const noexcept { return origin_y_m_; }
  [[nodiscard]] double resolution_m() const noexcept { return resolution_m_; }

 private:
  void pack_row(const TerrainMap& map, const PlannerParams& planner, const RiskParams& risk,
                int padded_row, std::uint32_t dist_cap) noexcept;
  void row_distances(int padded_row, int radius_cells) noexcept;
  // Grows blocked cells within grow_cells; with dist_cap > 0 also stores the
  // squared distance (searched within search_cells, capped at dist_cap).
  void grow_row(int padded_row, int search_cells, int grow_cells, std::uint32_t dist_cap) noexcept;

  std::vector<std::uint32_t> cells_;
  std::vector<std::int32_t>
      row_distance_;                       // scratch: squared distance to a blocked cell in the row
  std::vector<std::uint8_t> row_blocked_;  // scratch: the row has a blocked cell
  int padded_width_ = 0;
  int padded_height_ = 0;
  double origin_x_m_ = 0.0;
  double origin_y_m_ = 0.0;
  double resolution_m_ = 1.0;
};

}  // namespace ramp::core
