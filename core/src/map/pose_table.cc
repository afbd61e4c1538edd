#include "ramp/core/map/pose_table.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ramp::core {

PoseTable::PoseTable(std::size_t max_bins, double step_s)
    : rotation_(max_bins, Eigen::Matrix3f::Identity()),
      translation_(max_bins, Eigen::Vector3f::Zero()),
      step_s_(step_s) {
  if (max_bins < 1 || !(step_s > 0.0)) {
    throw std::invalid_argument("PoseTable: need at least one bin and a positive step");
  }
}

Pose3 PoseTable::interpolate(std::span<const StampedPose> history, double t_s,
                             bool& clamped) noexcept {
  clamped = false;
  if (t_s <= history.front().stamp_s) {
    clamped = t_s < history.front().stamp_s && history.size() > 1;
    return history.front().pose;
  }
  if (t_s >= history.back().stamp_s) {
    clamped = t_s > history.back().stamp_s && history.size() > 1;
    return history.back().pose;
  }
  const auto it = std::upper_bound(history.begin(), history.end(), t_s,
                                   [](double t, const StampedPose& p) { return t < p.stamp_s; });
  const StampedPose& b = *it;
  const StampedPose& a = *(it - 1);
  const double span = b.stamp_s - a.stamp_s;
  const double u = span > 0.0 ? (t_s - a.stamp_s) / span : 0.0;
  Pose3 out;
  out.translation_m = a.pose.translation_m + u * (b.pose.translation_m - a.pose.translation_m);
  out.rotation = a.pose.rotation.slerp(u, b.pose.rotation);
  return out;
}

bool PoseTable::build(std::span<const StampedPose> history, double start_s, double span_s,
                      const Eigen::Vector3d& anchor_m, std::size_t& clamped_bins) noexcept {
  clamped_bins = 0;
  if (history.empty()) return false;
  const std::size_t capacity = rotation_.size();
  double step = step_s_;
  const double span = std::isfinite(span_s) && span_s > 0.0 ? span_s : 0.0;
  std::size_t bins = static_cast<std::size_t>(span / step) + 1;
  configured_step_ = bins <= capacity;
  if (bins > capacity) {
    bins = capacity;
    step = span / static_cast<double>(bins);
  }
  bins_ = bins;
  inv_step_ = static_cast<float>(1.0 / step);
  bool clamped = false;
  for (std::size_t i = 0; i < bins; ++i) {
    const double t = start_s + (static_cast<double>(i) + 0.5) * step;
    const Pose3 p = interpolate(history, t, clamped);
    if (clamped) ++clamped_bins;
    rotation_[i] = p.rotation.normalized().toRotationMatrix().cast<float>();
    translation_[i] = (p.translation_m - anchor_m).cast<float>();
  }
  return true;
}

}  // namespace ramp::core
