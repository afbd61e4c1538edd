// What the classifier decided about one return.
#pragma once

#include <cstdint>

namespace ramp::core {

enum class PointClass : std::uint8_t {
  kInvalid = 0,   // rejected before classification (non-finite, self-hit, over capacity)
  kGround = 1,    // drivable support: inflated into known free space
  kObstacle = 2,  // within the obstacle height band above the local ground
  kOther = 3,     // neither: small bumps below the band, overhangs above it, outside the grid
};

}  // namespace ramp::core
