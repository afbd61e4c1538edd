// Deskewing support: the sensor pose in odom, interpolated (lerp + slerp) from
// a pose history on a fixed time grid, so each point is transformed with the
// pose at its own timestamp at the cost of one table look-up. The grid step
// bounds the error: at 5 m/s and 0.5 ms it is under 1.3 mm.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <span>
#include <vector>

#include "ramp/core/types.hpp"

namespace ramp::core {

class PoseTable {
 public:
  // Preallocates max_bins entries. Throws std::invalid_argument if max_bins < 1.
  PoseTable(std::size_t max_bins, double step_s);

  // Fills the table over [start_s, start_s + span_s] from `history` (sorted by
  // stamp, sensor frame -> odom). The step grows if the span needs more bins
  // than were allocated. Returns the number of requested times that fell
  // outside the history (the nearest pose is used there); false if history is
  // empty. Real-time safe.
  // Translations are stored relative to `anchor_m` (odom) so floats stay precise.
  [[nodiscard]] bool build(std::span<const StampedPose> history, double start_s, double span_s,
                           const Eigen::Vector3d& anchor_m, std::size_t& clamped_bins) noexcept;

  [[nodiscard]] std::size_t bin_of(float time_s) const noexcept {
    const float b = time_s * inv_step_;
    if (!(b > 0.0f)) return 0;
    const auto i = static_cast<std::size_t>(b);
    return i < bins_ ? i : bins_ - 1;
  }
  [[nodiscard]] const Eigen::Matrix3f& rotation(std::size_t bin) const noexcept {
    return rotation_[bin];
  }
  // Sensor origin at the bin's time, relative to the anchor given to build().
  [[nodiscard]] const Eigen::Vector3f& translation(std::size_t bin) const noexcept {
    return translation_[bin];
  }
  [[nodiscard]] std::size_t bins() const noexcept { return bins_; }
  [[nodiscard]] std::size_t capacity() const noexcept { return rotation_.size(); }
  // False when the last build() had to grow the step (span over capacity bins).
  [[nodiscard]] bool configured_step() const noexcept { return configured_step_; }

  // Pose at absolute time t_s by interpolation of a sorted history; clamps at
  // the ends (sets `clamped`). Precondition: history non-empty.
  static Pose3 interpolate(std::span<const StampedPose> history, double t_s,
                           bool& clamped) noexcept;

 private:
  std::vector<Eigen::Matrix3f> rotation_;
  std::vector<Eigen::Vector3f> translation_;
  std::size_t bins_ = 1;
  double step_s_;
  float inv_step_ = 1.0f;
  bool configured_step_ = true;
};

}  // namespace ramp::core
