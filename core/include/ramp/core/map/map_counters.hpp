// What the map update saw and dropped: counters, not logs (read them any time
// between updates from the thread that calls update()).
#pragma once

#include <cstdint>

namespace ramp::core {

struct MapCounters {
  std::uint64_t updates = 0;
  std::uint64_t points_in = 0;
  std::uint64_t points_nonfinite = 0;      // NaN or inf coordinate or time
  std::uint64_t points_too_close = 0;      // within min_range_m: self-hits
  std::uint64_t points_over_capacity = 0;  // beyond max_points in one update
  std::uint64_t points_out_of_map = 0;     // valid but outside the rolling window
  std::uint64_t points_pose_clamped = 0;   // stamp outside the pose history: nearest pose used
  std::uint64_t points_ground = 0;
  std::uint64_t points_obstacle = 0;
  std::uint64_t points_other = 0;  // neither: below the obstacle band or above it
  std::uint64_t rays_traced = 0;   // raytracing baseline
  std::uint64_t updates_without_pose = 0;
  std::uint64_t updates_time_backwards = 0;  // stamp older than the last update: window reset
  std::uint64_t start_ground_cells = 0;      // cells taken as known ground at a (re)start
};

}  // namespace ramp::core
