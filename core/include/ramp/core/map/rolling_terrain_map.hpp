// The rolling 2.5D map of section II: ground point inflation (or the
// raytracing baseline) with persistent memory, plus the terrain layers the
// risk constraints read (elevation, normal, slope xi, Yaw(grad psi)).
//
// Threading: one thread calls update() / export_to() / the accessors; the
// object is not shared. With params.threads > 1 the update fans out inside a
// TBB arena of that many threads made at construction (the caller's only
// concurrency knob); with 1 no TBB call is made at all.
// Real time: construction allocates everything; update() and export_to()
// allocate nothing and never throw.
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "ramp/core/map/grid_window.hpp"
#include "ramp/core/map/ground_classifier.hpp"
#include "ramp/core/map/map_counters.hpp"
#include "ramp/core/map/map_params.hpp"
#include "ramp/core/map/point_class.hpp"
#include "ramp/core/map/pose_table.hpp"
#include "ramp/core/terrain_map.hpp"
#include "ramp/core/types.hpp"

namespace ramp::core {

enum class MapUpdateStatus : std::uint8_t {
  kOk,
  kNoPose,  // empty pose history: nothing changed (counted)
};

// The last update's points, in input order (first `size` of the slice), for
// scoring and pictures. Coordinates in odom.
struct MapPointsView {
  std::span<const PointClass> cls;
  std::span<const float> height_above_ground_m;  // NaN where unknown
  std::span<const float> x_m, y_m, z_m;          // relative to origin_m below
  double origin_x_m = 0.0, origin_y_m = 0.0, origin_z_m = 0.0;
};

struct BlockNormals;  // core/src/map/lane_normals.hpp

class RollingTerrainMap {
 public:
  // Throws std::invalid_argument on inconsistent parameters.
  explicit RollingTerrainMap(const MapParams& params);
  ~RollingTerrainMap();
  RollingTerrainMap(const RollingTerrainMap&) = delete;
  RollingTerrainMap& operator=(const RollingTerrainMap&) = delete;

  // One update from a slice (a whole scan or part of one; the update's stamp
  // is slice.scan_start_s). `sensor_poses`: the LiDAR frame in odom, sorted
  // by stamp, covering the slice's time span (nearest pose outside, counted).
  // The window recentres on the sensor first. Real-time safe.
  [[nodiscard]] MapUpdateStatus update(const ScanSlice& slice,
                                       std::span<const StampedPose> sensor_poses) noexcept;

  // Sizes `out` for this map (allocates; configuration time).
  void prepare(TerrainMap& out) const;
  // Copies the final map into `out` (lower-left = window origin, row 0 = lowest
  // y). False, and nothing written, if `out` was not prepared for this map.
  [[nodiscard]] bool export_to(TerrainMap& out) const noexcept;

  // Moves the window so (x, y) in odom is at its centre; cells that enter are
  // unknown. update() calls it; exposed for tests and for callers that move
  // the map without a scan.
  void recentre(double x_m, double y_m) noexcept;
  // Every cell unknown again, memory included (the window stays where it is):
  // for a caller whose pose frame jumped, so what the map holds is misplaced.
  // The next update applies start_ground_radius_m again.
  void clear() noexcept;

  [[nodiscard]] const MapCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const MapParams& params() const noexcept { return params_; }
  [[nodiscard]] const GridWindow& window() const noexcept { return window_; }
  [[nodiscard]] MapPointsView last_points() const noexcept;
  // Cell state of a global cell (unknown outside the window).
  [[nodiscard]] CellState state_at(double x_m, double y_m) const noexcept;

 private:
  void deskew(const ScanSlice& slice, std::size_t n, float t_lo_s, float t_hi_s) noexcept;
  void accumulate_ground(std::size_t n) noexcept;
  // accumulate_ground's two passes and a ground cell's id (map_inflation.cc).
  void point_slots(std::size_t n) noexcept;
  void mark_and_sum(std::size_t n) noexcept;
  std::uint32_t ground_cell_id(std::size_t s, int lc, int lr, int base_sc, int base_sr) noexcept;
  void inflate_ground() noexcept;
  void raytrace(std::size_t n) noexcept;
  void update_terrain() noexcept;
  void apply_memory() noexcept;
  void update_fov(std::size_t n, double stamp_s) noexcept;
  void update_shadow(double sensor_x_m, double sensor_y_m, double sensor_z_m,
                     double now_s) noexcept;
  static int fov_bin(double yaw_rad) noexcept;
  void assume_start_ground(double x_m, double y_m) noexcept;
  void clear_slot(std::size_t slot) noexcept;
  template <class Fn>
  void parallel_range(std::size_t n, std::size_t grain, const Fn& fn) const noexcept;

  MapParams params_;
  GridWindow window_;
  MapCounters counters_;
  PoseTable poses_;
  GroundClassifier classifier_;
  std::unique_ptr<tbb::task_arena> arena_;

  // Per-cell layers (storage order of the circular buffer).
  std::vector<std::uint32_t> free_seq_;  // last update that saw the cell free (0: never)
  std::vector<std::uint32_t> occ_seq_;   // last update that saw it occupied
  std::vector<CellState> state_;         // final map after memory
  std::vector<float> elevation_m_;       // NaN: no ground support
  std::vector<float> normal_x_, normal_y_, normal_z_;  // NaN: no normal
  std::vector<float> slope_rad_, ascent_yaw_rad_;
  std::vector<std::uint32_t> shadow_seq_;  // the update that last found the cell hidden
  // The lowest return's elevation tangent per direction (kFovBins around the
  // sensor) and when it was seen; older than kFovMaxAge_s: nothing returned.
  static constexpr int kFovBins = 720;
  static constexpr double kFovMaxAge_s = 0.25;
  std::vector<float> fov_tan_, fov_min_;
  std::vector<double> fov_stamp_s_;
  // Mean ground return of the cell, structure of arrays: weight 1 where the
  // cell ever had ground support (0: never; then the offsets and z are 0, so the
  // normal's sums need no test), offsets from the cell centre, z in odom.
  std::vector<float> mean_w_, mean_dx_m_, mean_dy_m_, mean_z_m_;
  // Normals are recomputed for the supported cells of the 16-cell column blocks
  // within normal_radius of a cell that got ground this update: a cell's normal
  // follows its neighbours' changes. A changed cell stamps (seq_) the blocks of
  // its own row within the radius; the rows within the radius are read back.
  static constexpr int kNormalBlock = 16;
  static constexpr int kMaxBlocks = 8192 / kNormalBlock;  // side <= 8192
  std::vector<std::uint32_t> normal_dirty_;               // per storage row x column block
  int normal_blocks_ = 0;                                 // column blocks per row
  void update_normals_block(int sr, int row, int b0, int first_col) noexcept;
  // update_normals_block's stages (terrain_layers.cc).
  bool block_empty(std::size_t centre) const noexcept;
  void block_moments(int sr, int row, int b0, std::size_t centre,
                     float (&sum)[10][kNormalBlock]) const noexcept;
  void store_block_normals(std::size_t centre, const BlockNormals& n) noexcept;
  void update_normal_cell(int sr, int row, int sc, int first_col) noexcept;
  void set_normal(std::size_t s, float cnt, float sx, float sy, float sz, float sxx, float sxy,
                  float sxz, float syy, float syz, float szz) noexcept;
  // Per-update scratch. A cell that got ground this update carries the tag
  // (seq_ << 32 | id); id indexes compact per-update arrays. 8 bytes a cell
  // keeps the per-point scatter in cache, and nothing is cleared per update.
  struct GroundSum {
    std::uint32_t n;
    float dx_m, dy_m, z_m;
  };
  std::vector<std::uint64_t> cell_tag_;
  std::vector<GroundSum> sum_;                         // by id
  std::vector<std::int32_t> ground_col_, ground_row_;  // by id: global cell
  std::vector<std::int32_t> ground_sc_, ground_sr_;    // by id: its storage slot column / row
  std::size_t ground_cells_ = 0;
  [[nodiscard]] bool has_ground_now(std::size_t slot) const noexcept {
    return static_cast<std::uint32_t>(cell_tag_[slot] >> 32) == seq_;
  }

  // Per-point scratch (max_points).
  std::vector<float> px_, py_, pz_;  // odom, relative to base_ (cell-grid aligned)
  std::vector<float> height_m_;
  std::vector<std::uint32_t> pslot_;  // storage slot of the point's cell; kOutside: not in window
  std::vector<PointClass> cls_;
  std::vector<std::uint16_t> bin_;
  std::size_t points_ = 0;
  double base_x_m_ = 0.0, base_y_m_ = 0.0, base_z_m_ = 0.0;
  int base_col_ = 0, base_row_ = 0;  // global cell of base_

  // Memory bookkeeping: stamps of recent updates, by sequence number.
  static constexpr std::size_t kStampRing = 4096;
  static constexpr std::uint32_t kOutside = UINT32_MAX;
  std::vector<double> stamp_ring_;
  std::uint32_t seq_ = 0;
  std::uint32_t window_first_seq_ = 1;  // oldest update inside memory_window_s
  bool centred_ = false;
  bool started_ = false;  // start_ground_radius_m applied since construction / clear()

  // Precomputed disc offsets (in cells).
  std::vector<std::int16_t> inflate_half_width_;  // per dy in [-R, R]
  int inflate_radius_cells_ = 0;
  std::vector<std::int16_t> normal_half_width_;  // per dy in [-r, r] of the normal disc
};

// Runs fn(begin, end) over [0, n): serially without an arena, else in chunks
// of at least `grain` inside it.
template <class Fn>
void RollingTerrainMap::parallel_range(std::size_t n, std::size_t grain,
                                       const Fn& fn) const noexcept {
  if (!arena_ || n <= grain) {
    fn(std::size_t{0}, n);
    return;
  }
  arena_->execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain),
                      [&](const tbb::blocked_range<std::size_t>& r) { fn(r.begin(), r.end()); });
  });
}

}  // namespace ramp::core
