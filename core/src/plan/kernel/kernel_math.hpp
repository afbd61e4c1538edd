// The small arithmetic every kernel stage shares: the lane-loop hint, clamps,
// a vectorisable square root, time prices and the packed map read.
#pragma once

#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>

#include "kernel_config.hpp"
#include "ramp/core/plan/planner_map.hpp"

namespace ramp::core::plan_detail {

// The lane loops touch only lane arrays, the read-only map and the per-step
// slices of the stored controls, which never overlap: tell the vectoriser so
// (otherwise clang gives up on "cannot identify array bounds" for the gather).
// RAMP_STEP_LOOP, for the long lane loops (a step, the braking-path probes,
// the corner circles), also interleaves their four vectors of 16 lanes: a
// step's body is longer than the core's out-of-order window, so one vector at
// a time ran its dependency chain (the motion, the map gather, the judgement
// of the cell) alone, the core waiting on each latency.
#if defined(__clang__)
#define RAMP_LANE_LOOP _Pragma("clang loop vectorize(assume_safety)")
#define RAMP_STEP_LOOP _Pragma("clang loop vectorize(assume_safety) interleave_count(4)")
#elif defined(__GNUC__)
#define RAMP_LANE_LOOP _Pragma("GCC ivdep")
#define RAMP_STEP_LOOP _Pragma("GCC ivdep")
#else
#define RAMP_LANE_LOOP
#define RAMP_STEP_LOOP
#endif

inline constexpr float kPif = std::numbers::pi_v<float>;
inline constexpr float kInfCost = INFINITY;

// A pair of wheel speeds (commands or noise), m/s.
struct Wheels {
  float left, right;
};

// fminf(fmaxf(v, lo), hi) to the bit. With clang on x86 (a NaN v gives lo;
// at v == lo or hi, v itself, so -0 stays -0) as a compare and a blend a
// side: the library functions cost a third instruction each for a NaN bound,
// which lo and hi never are. Elsewhere the library functions themselves
// (aarch64's fmaxnm orders -0 below +0, so the blend would move a bit there).
[[gnu::always_inline]] inline float clampf(float v, float lo, float hi) noexcept {
#if defined(__clang__) && defined(__x86_64__)
  const float above = v >= lo ? v : lo;
  return above <= hi ? above : hi;
#else
  return fminf(fmaxf(v, lo), hi);
#endif
}

// v clamped to [lo, hi], a NaN v to lo, the sign of a zero v not kept: one
// max and one min instruction. For values that are truncated to an integer
// next (cell_at), where -0 and +0 are the same cell.
[[gnu::always_inline]] inline float clamp_index(float v, float lo, float hi) noexcept {
  const float above = v > lo ? v : lo;
  return above < hi ? above : hi;
}

// sqrt(d2) for d2 >= 0 without the library call: sqrtf may set errno, so clang
// will not vectorise a lane loop that calls it (the kernel ran 5x slower).
// Bit-trick reciprocal square root plus three Newton steps: to float rounding
// (relative error < 2e-7 for d2 in [1e-30, 1e30]); d2 = 0 gives ~1e-15.
[[gnu::always_inline]] inline float sqrt_nonneg(float d2) noexcept {
  const float x = fmaxf(d2, 1e-30f);
  float y = std::bit_cast<float>(0x5F3759DFu - (std::bit_cast<std::uint32_t>(x) >> 1));
  for (int k = 0; k < 3; ++k) y *= 1.5f - 0.5f * x * y * y;
  return x * y;
}

[[gnu::always_inline]] inline float time_price(const TimePrice& p, float t_s) noexcept {
  return t_s * (p.linear + p.squared * t_s);
}

// Packed cell under a relative position (clamped into the padded grid). The
// offset is an int: a padded grid has fewer than 2^31 cells (PlannerMap::build),
// and 32-bit offsets make the lane loop's read one 16-lane gather.
[[gnu::always_inline]] inline std::uint32_t cell_at(const MapView& m, float x, float y) noexcept {
  const float fc = clamp_index(x * m.inv_res + m.col0, 0.0f, m.col_max);
  const float fr = clamp_index(y * m.inv_res + m.row0, 0.0f, m.row_max);
  return m.cells[static_cast<int>(fr) * m.stride + static_cast<int>(fc)];
}

[[gnu::always_inline]] inline std::uint32_t kind_of(std::uint32_t cell) noexcept {
  return cell & kCellKindMask;
}
[[gnu::always_inline]] inline bool is_kind(std::uint32_t kind, CellKind k) noexcept {
  return kind == static_cast<std::uint32_t>(k);
}

}  // namespace ramp::core::plan_detail
