// Construction, the update sequence, moving the window and export.
#include "ramp/core/map/rolling_terrain_map.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace ramp::core {

RollingTerrainMap::RollingTerrainMap(const MapParams& params)
    : params_(params),
      poses_(1024, params.deskew_step_s),
      classifier_(params.ground, params.size_m, static_cast<std::size_t>(params.max_points)) {
  if (!(params.resolution_m > 0.0) || !(params.size_m >= 4.0 * params.resolution_m)) {
    throw std::invalid_argument("map: size_m must be at least 4 cells of resolution_m");
  }
  if (params.max_points < 1 || params.threads < 1 || params.normal_min_cells < 3) {
    throw std::invalid_argument("map: max_points, threads >= 1 and normal_min_cells >= 3");
  }
  const int side = static_cast<int>(std::lround(params.size_m / params.resolution_m));
  if (side > 8192) throw std::invalid_argument("map: more than 8192 cells a side");
  window_ = GridWindow(side, params.resolution_m);
  const std::size_t cells = window_.cell_count();
  free_seq_.assign(cells, 0);
  occ_seq_.assign(cells, 0);
  shadow_seq_.assign(cells, 0);
  fov_tan_.assign(kFovBins, INFINITY);
  fov_min_.assign(kFovBins, INFINITY);
  fov_stamp_s_.assign(kFovBins, -INFINITY);
  state_.assign(cells, CellState::kUnknown);
  for (auto* layer :
       {&elevation_m_, &normal_x_, &normal_y_, &normal_z_, &slope_rad_, &ascent_yaw_rad_}) {
    layer->assign(cells, NAN);
  }
  for (auto* layer : {&mean_w_, &mean_dx_m_, &mean_dy_m_, &mean_z_m_}) layer->assign(cells, 0.0f);
  cell_tag_.assign(cells, 0);
  sum_.assign(cells, GroundSum{0, 0.0f, 0.0f, 0.0f});
  ground_col_.assign(cells, 0);
  ground_row_.assign(cells, 0);
  ground_sc_.assign(cells, 0);
  ground_sr_.assign(cells, 0);

  const auto np = static_cast<std::size_t>(params.max_points);
  px_.assign(np, 0.0f);
  py_.assign(np, 0.0f);
  pz_.assign(np, 0.0f);
  height_m_.assign(np, NAN);
  pslot_.assign(np, kOutside);
  cls_.assign(np, PointClass::kInvalid);
  bin_.assign(np, 0);
  stamp_ring_.assign(kStampRing, 0.0);

  // Disc of the inflation radius, as a half-width per row offset.
  const double r_cells = params.inflation_radius_m / params.resolution_m;
  inflate_radius_cells_ = static_cast<int>(std::floor(r_cells + 1e-6));
  for (int dy = -inflate_radius_cells_; dy <= inflate_radius_cells_; ++dy) {
    const double w = std::sqrt(std::max(0.0, r_cells * r_cells - dy * dy) + 1e-6);
    inflate_half_width_.push_back(static_cast<std::int16_t>(std::floor(w)));
  }
  // Neighbourhood of the normal estimate.
  const double n_cells = params.normal_radius_m / params.resolution_m;
  const int nr = static_cast<int>(std::floor(n_cells + 1e-6));
  for (int dy = -nr; dy <= nr; ++dy) {
    const double w = std::sqrt(std::max(0.0, n_cells * n_cells - dy * dy) + 1e-6);
    normal_half_width_.push_back(static_cast<std::int16_t>(std::floor(w)));
  }
  normal_blocks_ = (side + kNormalBlock - 1) / kNormalBlock;
  normal_dirty_.assign(static_cast<std::size_t>(side) * static_cast<std::size_t>(normal_blocks_),
                       0);
  if (params.threads > 1) arena_ = std::make_unique<tbb::task_arena>(params.threads);
}

RollingTerrainMap::~RollingTerrainMap() = default;

void RollingTerrainMap::clear_slot(std::size_t s) noexcept {
  free_seq_[s] = 0;
  occ_seq_[s] = 0;
  state_[s] = CellState::kUnknown;
  elevation_m_[s] = normal_x_[s] = normal_y_[s] = normal_z_[s] = NAN;
  slope_rad_[s] = ascent_yaw_rad_[s] = NAN;
  mean_w_[s] = mean_dx_m_[s] = mean_dy_m_[s] = mean_z_m_[s] = 0.0f;
}

void RollingTerrainMap::clear() noexcept {
  for (std::size_t s = 0; s < window_.cell_count(); ++s) clear_slot(s);
  started_ = false;
}

// A standing robot's LiDAR cannot see the ground under and around it (the
// lowest beam of a VLP-32C 1.5 m up meets flat ground 3.2 m away), so at the
// start that disc is unknown and a planner that treats unknown space as
// impenetrable cannot move at all. The robot stands on that ground: take it
// as known free, as elevation mappers initialise the ground under the robot.
// Only cells in which this update has no return at all: an object in the
// disc has its face seen by the higher beams, but with no ground seen around
// it the classifier cannot tell an obstacle ("other"), so such a cell stays
// unknown rather than free. No elevation either, so the slope constraints
// have nothing to test there until ground lands. Memory then keeps the cells
// until a scan says otherwise.
void RollingTerrainMap::assume_start_ground(double x_m, double y_m) noexcept {
  started_ = true;
  const double r_m = params_.start_ground_radius_m;
  if (!(r_m > 0.0)) return;
  // Give the cells holding a non-ground return this update the current tag
  // too, so that has_ground_now() below reads "has a return now" (a ground
  // cell is tagged already). Nothing after this reads the tags this update.
  const std::uint64_t returns_tag = static_cast<std::uint64_t>(seq_) << 32 | 0xFFFFFFFFu;
  for (std::size_t i = 0; i < points_; ++i) {
    if (pslot_[i] != kOutside && !has_ground_now(pslot_[i])) cell_tag_[pslot_[i]] = returns_tag;
  }
  const int rc = static_cast<int>(std::ceil(r_m / params_.resolution_m));
  const int c0 = window_.col_of(x_m), r0 = window_.row_of(y_m);
  for (int dr = -rc; dr <= rc; ++dr) {
    for (int dc = -rc; dc <= rc; ++dc) {
      const double dx = window_.centre_m(c0 + dc) - x_m, dy = window_.centre_m(r0 + dr) - y_m;
      if (dx * dx + dy * dy > r_m * r_m || !window_.contains(c0 + dc, r0 + dr)) continue;
      const std::size_t s = window_.index(c0 + dc, r0 + dr);
      if (occ_seq_[s] != 0 || free_seq_[s] != 0 || has_ground_now(s)) continue;
      free_seq_[s] = seq_;
      ++counters_.start_ground_cells;
    }
  }
}

void RollingTerrainMap::recentre(double x_m, double y_m) noexcept {
  const int side = window_.side();
  const int col0 = window_.col_of(x_m) - side / 2;
  const int row0 = window_.row_of(y_m) - side / 2;
  const int old_col0 = window_.origin_col();
  const int old_row0 = window_.origin_row();
  window_.set_origin(col0, row0);
  if (!centred_) {
    centred_ = true;  // everything is still unknown from construction
    return;
  }
  const int dc = col0 - old_col0;
  const int dr = row0 - old_row0;
  if (std::abs(dc) >= side || std::abs(dr) >= side) {
    clear();
    return;
  }
  // Only the slots of cells that enter are reused: clear them (nothing moves).
  const int c_first = dc > 0 ? old_col0 + side : col0;
  for (int k = 0; k < std::abs(dc); ++k) {
    const int sc = window_.wrap(c_first + k);
    for (int sr = 0; sr < side; ++sr) clear_slot(window_.slot_index(sc, sr));
  }
  const int r_first = dr > 0 ? old_row0 + side : row0;
  for (int k = 0; k < std::abs(dr); ++k) {
    const int sr = window_.wrap(r_first + k);
    for (int sc = 0; sc < side; ++sc) clear_slot(window_.slot_index(sc, sr));
  }
}

MapUpdateStatus RollingTerrainMap::update(const ScanSlice& slice,
                                          std::span<const StampedPose> sensor_poses) noexcept {
  if (sensor_poses.empty()) {
    ++counters_.updates_without_pose;
    return MapUpdateStatus::kNoPose;
  }
  const std::size_t capacity = px_.size();
  const std::size_t n = slice.points ? std::min(slice.count, capacity) : 0;
  counters_.points_in += slice.count;
  if (slice.count > n) counters_.points_over_capacity += slice.count - n;

  // Points are kept relative to a cell corner near the sensor: floats stay
  // precise however far the robot is from the odom origin.
  bool clamped = false;
  const Pose3 start = PoseTable::interpolate(sensor_poses, slice.scan_start_s, clamped);
  base_col_ = window_.col_of(start.translation_m.x());
  base_row_ = window_.row_of(start.translation_m.y());
  base_x_m_ = base_col_ * params_.resolution_m;
  base_y_m_ = base_row_ * params_.resolution_m;
  base_z_m_ = start.translation_m.z();
  // One pass over the points' times: the scan's time span (latest finite
  // positive stamp: non-negative floats order like their bit patterns, and
  // negatives, infinities and NaNs all compare above +inf's pattern, so it is
  // an integer max) and each point's pose bin at the configured step. deskew()
  // clamps the bins to the table, or redoes them if the span needs a longer step.
  std::uint32_t span_bits = 0;
  {
    const float inv_step = static_cast<float>(1.0 / params_.deskew_step_s);
    const auto last_bin = static_cast<float>(poses_.capacity() - 1);
    const LidarPoint* pts = slice.points;
    std::uint16_t* bin = bin_.data();
    for (std::size_t i = 0; i < n; ++i) {
      const float t = pts[i].time_s;
      const auto u = std::bit_cast<std::uint32_t>(t);
      span_bits = std::max(span_bits, u < 0x7f800000u ? u : 0u);
      const float b = t * inv_step;
      bin[i] = static_cast<std::uint16_t>(b > 0.0f ? std::min(b, last_bin) : 0.0f);
    }
  }
  const float span_s = std::bit_cast<float>(span_bits);
  std::size_t clamped_bins = 0;  // counted per point in deskew()
  (void)poses_.build(sensor_poses, slice.scan_start_s, span_s,
                     Eigen::Vector3d(base_x_m_, base_y_m_, base_z_m_), clamped_bins);
  recentre(start.translation_m.x(), start.translation_m.y());

  // Sequence numbers stand for stamps in the per-cell layers (4 bytes a cell).
  const double stamp = slice.scan_start_s;
  const double last = seq_ > 0 ? stamp_ring_[seq_ % kStampRing] : stamp;
  ++seq_;
  stamp_ring_[seq_ % kStampRing] = stamp;
  if (stamp < last) {
    ++counters_.updates_time_backwards;
    window_first_seq_ = seq_;
  }
  while (window_first_seq_ < seq_ &&
         (stamp_ring_[window_first_seq_ % kStampRing] < stamp - params_.memory_window_s ||
          seq_ - window_first_seq_ >= kStampRing)) {
    ++window_first_seq_;
  }

  // Points whose time the pose history does not cover got its nearest end.
  const double t_lo = sensor_poses.size() > 1 ? sensor_poses.front().stamp_s : -INFINITY;
  const double t_hi = sensor_poses.size() > 1 ? sensor_poses.back().stamp_s : INFINITY;
  deskew(slice, n, static_cast<float>(t_lo - slice.scan_start_s),
         static_cast<float>(t_hi - slice.scan_start_s));
  const Eigen::Vector3f& origin = poses_.translation(0);
  classifier_.classify(px_.data(), py_.data(), pz_.data(), n, origin.x(), origin.y(), cls_.data(),
                       height_m_.data());
  points_ = n;
  accumulate_ground(n);
  if (params_.method == MapMethod::kRaytrace) {
    raytrace(n);
  } else {
    inflate_ground();
  }
  update_terrain();
  if (!started_) assume_start_ground(start.translation_m.x(), start.translation_m.y());
  apply_memory();
  update_fov(n, stamp);
  update_shadow(start.translation_m.x(), start.translation_m.y(), start.translation_m.z(), stamp);
  ++counters_.updates;
  return MapUpdateStatus::kOk;
}

void RollingTerrainMap::prepare(TerrainMap& out) const {
  out.resize(window_.side(), window_.side());
  out.resolution_m = params_.resolution_m;
}

bool RollingTerrainMap::export_to(TerrainMap& out) const noexcept {
  const int side = window_.side();
  const std::size_t cells = window_.cell_count();
  if (out.width != side || out.height != side || out.state.size() != cells ||
      out.slope_rad.size() != cells || out.ascent_yaw_rad.size() != cells ||
      out.elevation_m.size() != cells || out.hidden.size() != cells) {
    return false;
  }
  out.resolution_m = params_.resolution_m;
  out.origin_x_m = window_.origin_col() * params_.resolution_m;
  out.origin_y_m = window_.origin_row() * params_.resolution_m;
  // Unwrap the circular buffer: each row is two contiguous runs.
  const int first = window_.wrap(window_.origin_col());
  const auto head = static_cast<std::size_t>(side - first);
  const auto tail = static_cast<std::size_t>(first);
  auto copy_row = [&](const auto& src, auto& dst, int r) {
    const std::size_t s = window_.slot_index(0, window_.wrap(window_.origin_row() + r));
    const std::size_t d = static_cast<std::size_t>(r) * static_cast<std::size_t>(side);
    std::memcpy(&dst[d], &src[s + tail], head * sizeof(src[0]));
    std::memcpy(&dst[d + head], &src[s], tail * sizeof(src[0]));
  };
  for (int r = 0; r < side; ++r) {
    copy_row(state_, out.state, r);
    copy_row(slope_rad_, out.slope_rad, r);
    copy_row(ascent_yaw_rad_, out.ascent_yaw_rad, r);
    copy_row(elevation_m_, out.elevation_m, r);
    const std::size_t d = static_cast<std::size_t>(r) * static_cast<std::size_t>(side);
    const std::size_t s = window_.slot_index(0, window_.wrap(window_.origin_row() + r));
    for (std::size_t i = 0; i < head; ++i) out.hidden[d + i] = shadow_seq_[s + tail + i] == seq_;
    for (std::size_t i = 0; i < tail; ++i) out.hidden[d + head + i] = shadow_seq_[s + i] == seq_;
  }
  return true;
}

CellState RollingTerrainMap::state_at(double x_m, double y_m) const noexcept {
  const int c = window_.col_of(x_m);
  const int r = window_.row_of(y_m);
  if (!window_.contains(c, r)) return CellState::kUnknown;
  return state_[window_.index(c, r)];
}

MapPointsView RollingTerrainMap::last_points() const noexcept {
  MapPointsView v;
  v.cls = {cls_.data(), points_};
  v.height_above_ground_m = {height_m_.data(), points_};
  v.x_m = {px_.data(), points_};
  v.y_m = {py_.data(), points_};
  v.z_m = {pz_.data(), points_};
  v.origin_x_m = base_x_m_;
  v.origin_y_m = base_y_m_;
  v.origin_z_m = base_z_m_;
  return v;
}

}  // namespace ramp::core
