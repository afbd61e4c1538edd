// CLOCK_MONOTONIC in nanoseconds: the one time base of the runtime.
#pragma once

#include <time.h>

#include <cerrno>

#include <cstdint>

namespace ramp::rt {

inline constexpr std::int64_t kNsPerS = 1'000'000'000;

[[nodiscard]] inline std::int64_t monotonic_now_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

[[nodiscard]] inline timespec to_timespec(std::int64_t ns) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / kNsPerS);
  ts.tv_nsec = static_cast<long>(ns % kNsPerS);
  return ts;
}

// Sleeps until the absolute CLOCK_MONOTONIC time, resuming after signals.
inline void sleep_until_ns(std::int64_t deadline_ns) noexcept {
  const timespec ts = to_timespec(deadline_ns);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace ramp::rt
