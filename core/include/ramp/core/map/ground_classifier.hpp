// Geometric ground classifier, gravity-aligned (points already in odom axes).
//
// 1. A coarse grid (cell_size_m) keeps the two lowest returns of each cell; the
//    cell's reference height is the lowest, or the second lowest when the lowest
//    sits more than a step below it (a lone multipath return under the ground).
// 2. Pits (a cell far below the second lowest of its neighbours: multipath
//    ghosts) are dropped, then a lower envelope g = min over cells c' of
//    ref(c') + tan(slope) * d(c, c') (two chamfer passes) is the highest ground
//    the slope limit allows, once at max_ground_slope_deg and once at
//    flat_slope_deg. A cell has ground support if its reference is within a step
//    of the steep envelope AND either within a step of the gentle one or on a
//    genuine slope (steeply supported neighbours both above and below it, as on
//    a ramp). Car roofs, truck tops and wall tops are flat and far above the
//    gentle cone; object flanks have nothing supported above them. This is what
//    the paper's "sharp increase in height" rule and a plain per-cell jump miss.
//    A small group of supported cells with only unseen space around it (a rock
//    top seen over a crest, the plateau behind it out of sight) keeps its support
//    only if it lies within a step of the ground seen around it plus
//    island_slope_deg across the unseen gap: ground with no ground support
//    around it is not known free (the paper's ground point inflation).
// 3. A point is ground if it is within max_step_height_m plus the cell's rise
//    on a slope above its supported cell's reference (only 5 cm when the cell
//    also holds something tall: the base of a wall is not ground); otherwise it
//    is an obstacle if its height above the local ground (the reference, or the
//    steep envelope where there is no support), less the rise a slope can bring
//    into the cell (a 30 deg slope rises 0.29 m across a 0.5 m cell), is inside
//    the obstacle band.
// Preallocated at construction; classify() is real-time safe.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "ramp/core/map/map_params.hpp"
#include "ramp/core/map/point_class.hpp"

namespace ramp::core {

class GroundClassifier {
 public:
  // extent_m: side of the square grid centred on the sensor. Throws std::invalid_argument.
  GroundClassifier(const GroundClassifierParams& params, double extent_m, std::size_t max_points);

  // Points (n <= max_points) in a gravity-aligned frame, z up; the grid is
  // centred on (centre_x_m, centre_y_m). Points whose cls is kInvalid on entry
  // are skipped (their height is set NaN). Writes cls and height_m (above the
  // local ground; NaN if none).
  void classify(const float* x_m, const float* y_m, const float* z_m, std::size_t n,
                float centre_x_m, float centre_y_m, PointClass* cls, float* height_m) noexcept;

 private:
  // The stages of classify(), in order (ground_classifier.cc says why each).
  void cell_stats(const float* x_m, const float* y_m, const float* z_m, std::size_t n,
                  float centre_x_m, float centre_y_m, PointClass* cls, float* height_m) noexcept;
  void reference_heights(float step) noexcept;
  void drop_pits(float step, float d2) noexcept;
  void mark_support(float step) noexcept;
  void ground_allowance(float step, float band_lo, float d1, float d2) noexcept;
  void unsupported_lift(float step, float d1) noexcept;
  // Cell k's reference is within a step of the steep envelope.
  bool steep(int k, float step) const noexcept {
    return ref_[k] != kEmpty && ref_[k] <= envelope_[k] + step;
  }
  bool supported(int k) const noexcept { return support_[static_cast<std::size_t>(k)] != 0; }
  float axis_rise(int k, int i, int s) const noexcept;
  // Per cell, inlined into ground_allowance's loop (no call, out values in registers).
  [[gnu::always_inline]] bool object_flank(int k, bool slope_cell, float step, float& up8,
                                           float& down8) const noexcept;
  [[gnu::always_inline]] float slope_lift(int k, int r, int c, float rise, float slope_rise,
                                          float d1) const noexcept;
  // Marks and appends to island_ from `tail` the group of supported cells around
  // start (breadth first); the new tail.
  std::size_t group_from(int start, std::size_t tail) noexcept;
  void drop_islands(float step) noexcept;

  static constexpr float kEmpty = std::numeric_limits<float>::infinity();  // ref_ of an empty cell
  GroundClassifierParams params_;
  int side_;
  float cell_m_;
  float inv_cell_m_;
  float slope_tan_;
  float flat_tan_;
  float island_tan_;
  struct CellStats {
    float low1, low2;  // two lowest returns
    float high;        // highest return
  };
  std::vector<CellStats> stats_;  // one cache access per point
  std::vector<float> ref_;        // reference height (+inf: empty)
  std::vector<float> envelope_;   // lower envelope at max_ground_slope_deg
  std::vector<float> gentle_;     // lower envelope at flat_slope_deg
  std::vector<std::uint8_t> support_;
  std::vector<std::int32_t> island_;  // the groups of supported cells, one after another
  std::vector<std::pair<std::int32_t, std::int32_t>> groups_;  // small groups' [begin, end)
  std::vector<std::uint8_t> seen_;                             // cell already in a group
  std::vector<float> reach_;      // lower envelope from the large groups, island_slope_deg
  std::vector<float> allowance_;  // ground tolerance above ref; < 0: unsupported
  std::vector<float> lift_;       // terrain rise across the cell: not obstacle height
  std::vector<std::int32_t> point_cell_;
};

}  // namespace ramp::core
