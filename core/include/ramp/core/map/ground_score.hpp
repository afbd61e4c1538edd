// Ground-classification score under the protocol of shared data/ground/README:
// SemanticKITTI ground = {40, 44, 48, 49, 60, 72}, left out {0, 1, 70};
// RELLIS-3D ground = {1, 3, 10, 23, 31, 33}, left out {0}; (0,0,0) no-returns
// are dropped in both. A point predicted anything but kGround counts as
// predicted non-ground. Offline helper (no allocation, but not used on the robot).
#pragma once

#include <cstdint>
#include <span>

#include "ramp/core/map/point_class.hpp"
#include "ramp/core/types.hpp"

namespace ramp::core {

enum class LabelSet { kSemanticKitti, kRellis3d };

struct GroundScore {
  std::uint64_t true_ground = 0;    // labelled ground, predicted ground
  std::uint64_t false_ground = 0;   // labelled non-ground, predicted ground
  std::uint64_t missed_ground = 0;  // labelled ground, predicted non-ground
  std::uint64_t true_other = 0;
  std::uint64_t left_out = 0;
  // Percent; 0 when undefined.
  [[nodiscard]] double precision() const noexcept;
  [[nodiscard]] double recall() const noexcept;
  [[nodiscard]] double f1() const noexcept;
};

// SemanticKITTI if any label (low 16 bits) is one of its ground classes
// {40, 44, 48, 49, 60, 72}, else RELLIS-3D.
LabelSet guess_label_set(std::span<const std::uint32_t> labels) noexcept;

// The three spans have the same length (the points in file order).
GroundScore score_ground(std::span<const LidarPoint> points, std::span<const std::uint32_t> labels,
                         std::span<const PointClass> predicted, LabelSet set) noexcept;

}  // namespace ramp::core
