// The platforms' ceilings and the cross-checks that keep a configuration
// within what the body, its sensing and its drives allow. Configuration time.
#include "app/config/platform_rules.hpp"

#include <algorithm>

#include "app/config/schema_yaml.hpp"
#include "app/config/settings.hpp"
#include "ramp/hal/can/cia402_commissioning.hpp"

namespace ramp::app {
namespace {

using schema::show;

// Speeds: Clearpath's data sheets (Warthog 18 km/h, Husky A200 1.0 m/s; the
// bench's Warthog body as the real one). Accelerations: the bench's Warthog
// brakes harder than it speeds up (docs/results/platform.md "The bench Warthog's
// braking", docs/sim.md "Braking harder than it speeds up"); the Husky's stock
// controller (husky_control) limits it to 3 m/s^2.
constexpr PlatformLimits kSimWarthog{5.0, 5.0, 6.0, false};
constexpr PlatformLimits kWarthog{5.0, 5.0, 6.0, true};
constexpr PlatformLimits kHusky{1.0, 3.0, 3.0, true};

void at_most(const std::string& key, double found, double ceiling, const std::string& why,
             std::vector<std::string>& problems) {
  if (found <= ceiling) return;
  problems.push_back(key + ": found '" + show(found) + "', allowed: at most " + show(ceiling) +
                     " (" + why + ")");
}

void ceilings(const Settings& s, std::vector<std::string>& problems) {
  const PlatformLimits& lim = platform_limits(s.platform);
  const std::string of =
      "the ceiling of platform " + std::string(core::choice_name(kPlatformNames, s.platform));
  at_most("vehicle.max_wheel_speed_mps", s.vehicle.max_wheel_speed_mps, lim.top_speed_mps, of,
          problems);
  at_most("can.max_wheel_mps", s.can.max_wheel_mps, lim.top_speed_mps, of, problems);
  at_most("vehicle.max_wheel_accel_mps2", s.vehicle.max_wheel_accel_mps2, lim.max_accel_mps2, of,
          problems);
  at_most(s.vehicle.max_wheel_decel_mps2 > 0.0 ? "vehicle.max_wheel_decel_mps2"
                                               : "vehicle.max_wheel_accel_mps2 (the braking limit)",
          s.vehicle.brake_decel_mps2(), lim.max_decel_mps2, of, problems);
  at_most("watchdog.stop_decel_mps2", s.watchdog.stop_decel_mps2, lim.max_decel_mps2, of, problems);
  // The wheels are never told more than the planner plans for.
  at_most("can.max_wheel_mps", s.can.max_wheel_mps, s.vehicle.max_wheel_speed_mps,
          "vehicle.max_wheel_speed_mps", problems);
}

// A controlled stop from top speed ends where the robot can still see: it
// starts at most the longest input timeout after the last good input, then
// brakes at watchdog.stop_decel_mps2. The sensing range is the smaller of the
// LiDAR's range and the map's half side: the planner sees nothing beyond the
// map, the map nothing beyond the LiDAR.
void stop_within_sight(const Settings& s, std::vector<std::string>& problems) {
  const double v = s.vehicle.max_wheel_speed_mps;
  const double detect_s =
      std::max({s.watchdog.pose_timeout_s, s.watchdog.lidar_timeout_s, s.watchdog.map_timeout_s});
  const double range_m = std::min(s.lidar.max_range_m, 0.5 * s.map.size_m);
  const double a = s.watchdog.stop_decel_mps2;
  const double stop_m = v * detect_s + v * v / (2.0 * a);
  if (stop_m <= range_m) return;
  const double room_m = range_m - v * detect_s;
  const std::string needed =
      room_m > 0.0 ? "at least " + show(v * v / (2.0 * room_m)) + " m/s^2" : "none";
  problems.push_back("watchdog.stop_decel_mps2: found '" + show(a) + "', allowed: " + needed +
                     " (a controlled stop from vehicle.max_wheel_speed_mps " + show(v) +
                     " m/s, begun " + show(detect_s) + " s after the last input, takes " +
                     show(stop_m) + " m; the sensing range is " + show(range_m) +
                     " m, the smaller of lidar.max_range_m and half map.size_m)");
}

// CiA 402 drives stop on their own when ramp dies only if they watch its
// heartbeat (0x1016); only a bench with the wheels off the ground may go without.
void drives_watch_ramp(const Settings& s, std::vector<std::string>& problems) {
  if (s.can.protocol != hal::CanProtocol::kCia402 || s.watchdog.on_bench) return;
  if (s.can.consumer_heartbeat_timeout_s > 0.0) return;
  problems.push_back("can.consumer_heartbeat_timeout_s: found '" +
                     show(s.can.consumer_heartbeat_timeout_s) +
                     "', allowed: above 0 with CiA 402 drives off the bench (watchdog.on_bench "
                     "false): the drives' own stop when ramp's heartbeat stops");
}

// The drives' own stop (a lost heartbeat, 0x6007 quick stop) is no gentler
// than ramp's controlled stop, whose distance stop_within_sight() checks, and
// within what the body can brake; off the bench it runs on the quick stop
// ramp 0x6085 that ramp commissions and reads back (the other 0x605A codes
// stop at a deceleration ramp does not set).
void drives_stop_themselves(const Settings& s, std::vector<std::string>& problems) {
  hal::check_optional_objects(s.can.optional_objects, problems);
  if (s.can.protocol != hal::CanProtocol::kCia402) return;
  const double a = s.can.quick_stop_decel_mps2;
  if (a < s.watchdog.stop_decel_mps2) {
    problems.push_back("can.quick_stop_decel_mps2: found '" + show(a) + "', allowed: at least " +
                       "watchdog.stop_decel_mps2 (" + show(s.watchdog.stop_decel_mps2) +
                       "): the drives' own stop no longer than ramp's controlled stop");
  }
  const PlatformLimits& lim = platform_limits(s.platform);
  at_most("can.quick_stop_decel_mps2", a, lim.max_decel_mps2,
          "the ceiling of platform " + std::string(core::choice_name(kPlatformNames, s.platform)),
          problems);
  const auto o = s.can.quick_stop_option;
  if (s.watchdog.on_bench || o == hal::QuickStopOption::kQuickStopRamp ||
      o == hal::QuickStopOption::kQuickStopRampStay) {
    return;
  }
  problems.push_back("can.quick_stop_option: found '" +
                     std::string(core::choice_name(hal::kQuickStopOptionNames, o)) +
                     "', allowed: 'quick_stop_ramp' or 'quick_stop_ramp_stay' off the bench "
                     "(watchdog.on_bench false): the stop at can.quick_stop_decel_mps2 (0x6085)");
}

// A goal taken must be reachable at top speed before it expires.
void goals_reachable(const Settings& s, std::vector<std::string>& problems) {
  const double timeout_s = s.watchdog.goal_timeout_s;
  if (timeout_s <= 0.0) return;
  const double needed_s = s.dds.goal_reach_m(s.map.size_m) / s.vehicle.max_wheel_speed_mps;
  if (timeout_s >= needed_s) return;
  problems.push_back("watchdog.goal_timeout_s: found '" + show(timeout_s) +
                     "', allowed: 0 (never) or at least " + show(needed_s) +
                     " s (the farthest goal taken, dds.goal_max_distance_m, at "
                     "vehicle.max_wheel_speed_mps)");
}

}  // namespace

const PlatformLimits& platform_limits(Platform p) noexcept {
  switch (p) {
    case Platform::kWarthog:
      return kWarthog;
    case Platform::kHusky:
      return kHusky;
    case Platform::kSimWarthog:
      break;
  }
  return kSimWarthog;
}

void check_platform_limits(const Settings& s, std::vector<std::string>& problems) {
  ceilings(s, problems);
  stop_within_sight(s, problems);
  drives_watch_ramp(s, problems);
  drives_stop_themselves(s, problems);
  goals_reachable(s, problems);
}

}  // namespace ramp::app
