// What a configuration says it is (its `platform` key) and what that allows:
// per platform the ceilings no file may exceed, and whether the file may take
// the struct defaults (the simulated Warthog's) or must set every key itself.
// Configuration time only.
#pragma once

#include <string>
#include <vector>

#include "ramp/core/param_schema.hpp"

namespace ramp::app {

struct Settings;

// sim-warthog: the bench's simulated Warthog, the struct defaults; only it
// (and tests) may leave keys to them. warthog, husky: real robots.
enum class Platform { kSimWarthog, kWarthog, kHusky };
inline constexpr core::ChoiceNames<Platform, 3> kPlatformNames{
    {{"sim-warthog", Platform::kSimWarthog},
     {"warthog", Platform::kWarthog},
     {"husky", Platform::kHusky}}};

// The ceilings of one platform: what the body can do at all, whatever a file
// asks for. Speeds from the data sheets; accelerations from what the bench's
// bodies follow (docs/sim.md) and the robots' stock controllers.
struct PlatformLimits {
  double top_speed_mps;   // vehicle.max_wheel_speed_mps, can.max_wheel_mps
  double max_accel_mps2;  // vehicle.max_wheel_accel_mps2
  double max_decel_mps2;  // vehicle.max_wheel_decel_mps2, watchdog.stop_decel_mps2
  bool sets_every_key;    // a real robot: no key left to the simulated Warthog's defaults
};
[[nodiscard]] const PlatformLimits& platform_limits(Platform p) noexcept;

// The keys a robot config may leave out: those the pipeline preset sets
// (planner.pipeline decides them).
[[nodiscard]] const std::vector<std::string>& preset_keys();

// The platform's ceilings and the safety cross-checks (command limit within
// the vehicle's, a controlled stop within sensing range, the drives' own
// heartbeat watch on, their own stop no gentler than ramp's): one problem
// line per rule broken.
void check_platform_limits(const Settings& s, std::vector<std::string>& problems);

}  // namespace ramp::app
