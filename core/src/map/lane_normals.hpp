// The normals of a block of 16 cells at once, one vector lane a cell, from
// their neighbourhoods' moments (RollingTerrainMap::update_normals_block), and
// the library-free math it needs so the lane loop vectorises. Private to
// core/map (and its tests).
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace ramp::core {

inline constexpr int kNormalLanes = 16;

// Per lane: unit normal (n_z >= 0), slope acos(n_z), ascent yaw, and whether
// the neighbourhood had enough cells and was not degenerate.
struct BlockNormals {
  alignas(64) float nx[kNormalLanes], ny[kNormalLanes], nz[kNormalLanes];
  alignas(64) float slope[kNormalLanes], yaw[kNormalLanes];
  alignas(64) int good[kNormalLanes];
};

// atan2 without a library call, so the lane loops vectorise: the Cephes atanf
// reduction and polynomial (relative error ~1e-7 on [0, 1]).
inline float atan_unit(float a) noexcept {  // a in [0, 1]
  const bool hi = a > 0.41421356f;
  const float t = hi ? (a - 1.0f) / (a + 1.0f) : a;
  const float z = t * t;
  const float p = (((8.05374449538e-2f * z - 1.38776856032e-1f) * z + 1.99777106478e-1f) * z -
                   3.33329491539e-1f) *
                      z * t +
                  t;
  return hi ? p + std::numbers::pi_v<float> / 4 : p;
}
// 1/sqrt(x) for x in [1, 4] without a library call (std::sqrt keeps its errno
// path, which stops vectorisation): bit guess and three Newton steps, to float
// precision.
inline float rsqrt_unit(float x) noexcept {
  float y = std::bit_cast<float>(0x5f3759dfu - (std::bit_cast<std::uint32_t>(x) >> 1));
  for (int k = 0; k < 3; ++k) y = y * (1.5f - 0.5f * x * y * y);
  return y;
}
// sqrt(a^2 + b^2), scaled so rsqrt_unit sees [1, 2].
inline float hypot_fast(float a, float b) noexcept {
  const float m = std::max(std::fabs(a), std::fabs(b));
  if (!(m > 1e-20f)) return m;  // (and NaN)
  const float u = a / m, v = b / m;
  const float q = u * u + v * v;
  return m * q * rsqrt_unit(q);
}
inline float atan2_fast(float y, float x) noexcept {
  const float ax = std::fabs(x), ay = std::fabs(y);
  const float lo = std::min(ax, ay), hi = std::max(ax, ay);
  float r = atan_unit(hi > 0.0f ? lo / hi : 0.0f);
  r = ay > ax ? std::numbers::pi_v<float> / 2 - r : r;
  r = x < 0.0f ? std::numbers::pi_v<float> - r : r;
  return y < 0.0f ? -r : r;
}

// The eigenvector of every lane at once from the block's moments (sum: weight,
// sums of x, y, z, then xx, xy, xz, yy, yz, zz; a lane each): set_normal's
// arithmetic, branch-free (vectorised).
[[gnu::always_inline]] inline void lane_normals(const float (&sum)[10][kNormalLanes],
                                                float min_cells, BlockNormals& out) noexcept {
  for (int i = 0; i < kNormalLanes; ++i) {
    const float c = sum[0][i];
    bool ok = c >= min_cells;
    const float inv = 1.0f / std::max(c, 1.0f);
    const float mx = sum[1][i] * inv, my = sum[2][i] * inv, mz = sum[3][i] * inv;
    const float c00 = sum[4][i] * inv - mx * mx, c01 = sum[5][i] * inv - mx * my;
    const float c02 = sum[6][i] * inv - mx * mz, c11 = sum[7][i] * inv - my * my;
    const float c12 = sum[8][i] * inv - my * mz, c22 = sum[9][i] * inv - mz * mz;
    // Rows r0 = (c00 c01 c02), r1 = (c01 c11 c12), r2 = (c02 c12 c22);
    // adjugate columns a0 = r1 x r2, a1 = r2 x r0, a2 = r0 x r1.
    const float a0x = c11 * c22 - c12 * c12, a0y = c12 * c02 - c01 * c22,
                a0z = c01 * c12 - c11 * c02;
    const float a1x = c12 * c02 - c22 * c01, a1y = c22 * c00 - c02 * c02,
                a1z = c02 * c01 - c12 * c00;
    const float a2x = c01 * c12 - c02 * c11, a2y = c02 * c01 - c00 * c12,
                a2z = c00 * c11 - c01 * c01;
    // Only the direction matters between steps: scale by the largest
    // component (no square root); the degeneracy test is set_normal's up to
    // a factor sqrt(3) on its 1e-30 threshold.
    float vx = a2x, vy = a2y, vz = a2z;
    for (int it = 0; it < 3; ++it) {
      const float m = std::max(std::max(std::fabs(vx), std::fabs(vy)), std::fabs(vz));
      ok = ok && m > 1e-30f;
      const float k = ok ? 1.0f / m : 0.0f;
      const float ux = vx * k, uy = vy * k, uz = vz * k;
      if (it == 2) {  // unit length: |u| in [1, sqrt(3)]
        float r = rsqrt_unit(ux * ux + uy * uy + uz * uz);
        r = uz < 0.0f ? -r : r;
        vx = ux * r, vy = uy * r, vz = uz * r;
        break;
      }
      vx = a0x * ux + a1x * uy + a2x * uz;
      vy = a0y * ux + a1y * uy + a2y * uz;
      vz = a0z * ux + a1z * uy + a2z * uz;
    }
    out.nx[i] = vx, out.ny[i] = vy, out.nz[i] = vz;
    // Slope acos(n_z), as atan2 of the horizontal and vertical parts (better
    // conditioned near flat); ascent yaw atan2(-n_y, -n_x).
    out.slope[i] = atan2_fast(hypot_fast(out.nx[i], out.ny[i]), out.nz[i]);
    out.yaw[i] = atan2_fast(-out.ny[i], -out.nx[i]);
    out.good[i] = ok ? 1 : 0;
  }
}

}  // namespace ramp::core
