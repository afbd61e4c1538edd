#include "ramp/core/map/ground_score.hpp"

#include <algorithm>

namespace ramp::core {
namespace {

enum class Truth { kGround, kOther, kLeftOut };

Truth truth_of(std::uint32_t raw, LabelSet set) noexcept {
  const std::uint32_t c = raw & 0xFFFFu;
  if (set == LabelSet::kSemanticKitti) {
    switch (c) {
      case 40:
      case 44:
      case 48:
      case 49:
      case 60:
      case 72:
        return Truth::kGround;
      case 0:
      case 1:
      case 70:
        return Truth::kLeftOut;
      default:
        return Truth::kOther;
    }
  }
  switch (c) {
    case 1:
    case 3:
    case 10:
    case 23:
    case 31:
    case 33:
      return Truth::kGround;
    case 0:
      return Truth::kLeftOut;
    default:
      return Truth::kOther;
  }
}

}  // namespace

double GroundScore::precision() const noexcept {
  const auto d = true_ground + false_ground;
  return d ? 100.0 * static_cast<double>(true_ground) / static_cast<double>(d) : 0.0;
}
double GroundScore::recall() const noexcept {
  const auto d = true_ground + missed_ground;
  return d ? 100.0 * static_cast<double>(true_ground) / static_cast<double>(d) : 0.0;
}
double GroundScore::f1() const noexcept {
  const double p = precision();
  const double r = recall();
  return p + r > 0.0 ? 2.0 * p * r / (p + r) : 0.0;
}

LabelSet guess_label_set(std::span<const std::uint32_t> labels) noexcept {
  const bool kitti = std::any_of(labels.begin(), labels.end(), [](std::uint32_t raw) {
    const std::uint32_t c = raw & 0xFFFFu;
    return c == 40 || c == 44 || c == 48 || c == 49 || c == 60 || c == 72;
  });
  return kitti ? LabelSet::kSemanticKitti : LabelSet::kRellis3d;
}

GroundScore score_ground(std::span<const LidarPoint> points, std::span<const std::uint32_t> labels,
                         std::span<const PointClass> predicted, LabelSet set) noexcept {
  GroundScore s;
  const std::size_t n = std::min({points.size(), labels.size(), predicted.size()});
  for (std::size_t i = 0; i < n; ++i) {
    const LidarPoint& p = points[i];
    const Truth t = truth_of(labels[i], set);
    if (t == Truth::kLeftOut || (p.x_m == 0.0f && p.y_m == 0.0f && p.z_m == 0.0f)) {
      ++s.left_out;
      continue;
    }
    const bool g = predicted[i] == PointClass::kGround;
    if (t == Truth::kGround) {
      (g ? s.true_ground : s.missed_ground)++;
    } else {
      (g ? s.false_ground : s.true_other)++;
    }
  }
  return s;
}

}  // namespace ramp::core
