// Philox4x32-10 (Salmon et al., "Parallel random numbers: as easy as 1, 2, 3",
// SC'11): a counter-based generator. The numbers of sample k at step t are a
// pure function of (seed, k, t, iteration), so the noise is the same whatever
// thread draws it and in whatever order, and no generator state is shared.
// Written as plain scalar code on purpose: clang vectorises it across lanes.
#pragma once

#include <cstdint>

namespace ramp::core::plan_detail {

inline void philox4x32_10(std::uint32_t& c0, std::uint32_t& c1, std::uint32_t& c2,
                          std::uint32_t& c3, std::uint32_t k0, std::uint32_t k1) noexcept {
  for (int round = 0; round < 10; ++round) {
    const std::uint64_t p0 = std::uint64_t{0xD2511F53u} * c0;
    const std::uint64_t p1 = std::uint64_t{0xCD9E8D57u} * c2;
    const auto n0 = static_cast<std::uint32_t>(p1 >> 32) ^ c1 ^ k0;
    const auto n1 = static_cast<std::uint32_t>(p1);
    const auto n2 = static_cast<std::uint32_t>(p0 >> 32) ^ c3 ^ k1;
    const auto n3 = static_cast<std::uint32_t>(p0);
    c0 = n0;
    c1 = n1;
    c2 = n2;
    c3 = n3;
    k0 += 0x9E3779B9u;
    k1 += 0xBB67AE85u;
  }
}

// A unit-variance, zero-mean variate from 64 random bits: the sum of four
// 16-bit uniforms (Irwin-Hall, n = 4) rescaled. Bounded at +-3.46 sigma, which
// suits exploration noise, and needs no log or sin (unlike Box-Muller).
inline float irwin_hall4(std::uint32_t a, std::uint32_t b) noexcept {
  const std::uint32_t sum = (a & 0xFFFFu) + (a >> 16) + (b & 0xFFFFu) + (b >> 16);
  constexpr float kScale = 1.7320508f / 65536.0f;  // sqrt(12 / 4) per 2^16
  return (static_cast<float>(static_cast<std::int32_t>(sum)) + 2.0f - 131072.0f) * kScale;
}

}  // namespace ramp::core::plan_detail
