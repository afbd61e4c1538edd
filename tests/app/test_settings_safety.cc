// Safe configurations: a robot's file sets every key itself, no file exceeds
// its platform's ceilings, and the cross-checks that keep a stop within sight
// and the drives watching ramp. Each refusal names the key, the value found
// and what is allowed.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "app/config/platform_rules.hpp"
#include "app/config/settings.hpp"
#include "config_problems.hpp"

namespace ramp::app {
namespace {

std::string shipped(const std::string& name) {
  const std::string path = std::string(RAMP_SOURCE_DIR) + "/config/" + name + ".yaml";
  return read_config_file(path, "configuration", "a robot config");
}

// `text` with its first line starting with `from` replaced by `to` (removed
// when `to` is empty).
std::string edited(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find("\n" + from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at == std::string::npos) return text;
  const auto end = text.find('\n', at + 1);
  text.replace(at + 1, end - at, to.empty() ? "" : to + "\n");
  return text;
}

const auto problems_of = test::config_problems;

testing::AssertionResult refused_with(const std::string& yaml, const std::string& needle) {
  const auto p = problems_of(yaml);
  if (test::any_contains(p, needle)) return testing::AssertionSuccess();
  auto r = testing::AssertionFailure() << "no problem contains \"" << needle << "\"; problems:";
  for (const auto& line : p) r << "\n  " << line;
  return r;
}

TEST(RobotConfig, AKeyMissingFromARobotsFileIsAnErrorNamingIt) {
  for (const std::string robot : {"warthog", "husky"}) {
    const std::string text = edited(shipped(robot), "  max_wheel_speed_mps:", "");
    EXPECT_TRUE(refused_with(text,
                             "test.yaml: vehicle.max_wheel_speed_mps: missing, allowed: a "
                             "value set in the file (platform " +
                                 robot + " is a robot"))
        << robot;
    // A key with no value keeps the default: as missing as a key left out.
    EXPECT_TRUE(refused_with(edited(shipped(robot), "  stop_decel_mps2:", "  stop_decel_mps2:"),
                             "watchdog.stop_decel_mps2: missing"));
  }
}

TEST(RobotConfig, OnlyTheSimPlatformTakesTheDefaults) {
  EXPECT_TRUE(problems_of("platform: sim-warthog\nmap:\n  resolution_m: 0.2\n").empty());
  EXPECT_TRUE(refused_with("platform: warthog\n", "platform warthog is a robot"));
  EXPECT_TRUE(refused_with("platform: rover\n",
                           "platform: found 'rover', allowed: one of 'sim-warthog' 'warthog' "
                           "'husky'"));
  // The keys the pipeline preset decides may be left to it.
  const auto& preset = preset_keys();
  EXPECT_TRUE(std::find(preset.begin(), preset.end(), "planner.cost") != preset.end());
  // A real CAN bus is a robot's: a sim config driving one must name its platform.
  EXPECT_TRUE(refused_with("can:\n  transport: socketcan\n",
                           "can.transport: found 'socketcan', allowed: 'seqpacket' for platform "
                           "sim-warthog"));
}

// The preset's keys are exactly those the pipelines set differently.
TEST(RobotConfig, PresetKeysAreTheKeysThePipelinesChange) {
  std::set<std::string> changed;
  const std::string ramp = describe_settings(default_settings(core::Pipeline::kRamp));
  for (const auto p : {core::Pipeline::kP1, core::Pipeline::kP2, core::Pipeline::kP3}) {
    const std::string other = describe_settings(default_settings(p));
    for (const auto& key : settings_keys()) {
      const auto line = [&key](const std::string& text) {
        const auto at = text.find(key + ": ");
        return text.substr(at, text.find('\n', at) - at);
      };
      if (key != "planner.pipeline" && line(ramp) != line(other)) changed.insert(key);
    }
  }
  const auto& preset = preset_keys();
  EXPECT_EQ(changed, std::set<std::string>(preset.begin(), preset.end()));
}

TEST(PlatformCeilings, NoFileExceedsItsPlatformsSpeedAccelerationOrCommandLimit) {
  const std::string husky = shipped("husky");
  EXPECT_TRUE(refused_with(edited(husky, "  max_wheel_speed_mps:", "  max_wheel_speed_mps: 1.5"),
                           "vehicle.max_wheel_speed_mps: found '1.5', allowed: at most 1 (the "
                           "ceiling of platform husky)"));
  EXPECT_TRUE(refused_with(edited(husky, "  max_wheel_mps:", "  max_wheel_mps: 2"),
                           "can.max_wheel_mps: found '2', allowed: at most 1 (the ceiling of "
                           "platform husky)"));
  EXPECT_TRUE(refused_with(edited(husky, "  max_wheel_accel_mps2:", "  max_wheel_accel_mps2: 4"),
                           "vehicle.max_wheel_accel_mps2: found '4', allowed: at most 3"));
  const std::string warthog = shipped("warthog");
  EXPECT_TRUE(refused_with(edited(warthog, "  max_wheel_decel_mps2:", "  max_wheel_decel_mps2: 9"),
                           "vehicle.max_wheel_decel_mps2: found '9', allowed: at most 6"));
  EXPECT_TRUE(refused_with("vehicle:\n  max_wheel_speed_mps: 8\n",
                           "vehicle.max_wheel_speed_mps: found '8', allowed: at most 5 (the "
                           "ceiling of platform sim-warthog)"));
}

TEST(CrossChecks, TheCommandLimitStaysWithinTheVehiclesLimit) {
  EXPECT_TRUE(refused_with("vehicle:\n  max_wheel_speed_mps: 3\ncan:\n  max_wheel_mps: 4\n",
                           "can.max_wheel_mps: found '4', allowed: at most 3 "
                           "(vehicle.max_wheel_speed_mps)"));
  EXPECT_TRUE(
      problems_of("vehicle:\n  max_wheel_speed_mps: 3\ncan:\n  max_wheel_mps: 3\n").empty());
}

// From 5 m/s at 0.1 m/s^2 the stop takes 125 m: beyond the 50 m the map sees.
TEST(CrossChecks, AControlledStopFromTopSpeedEndsWithinTheSensingRange) {
  EXPECT_TRUE(refused_with("watchdog:\n  stop_decel_mps2: 0.1\n",
                           "watchdog.stop_decel_mps2: found '0.1', allowed: at least 0.263158 "
                           "m/s^2 (a controlled stop from vehicle.max_wheel_speed_mps 5 m/s"));
  EXPECT_TRUE(refused_with("watchdog:\n  stop_decel_mps2: 0.1\n",
                           "the sensing range is 50 m, the smaller of lidar.max_range_m and half "
                           "map.size_m"));
  EXPECT_TRUE(problems_of("watchdog:\n  stop_decel_mps2: 0.3\n").empty());
  // A short LiDAR range is the sensing range.
  EXPECT_TRUE(refused_with("lidar:\n  max_range_m: 10\nwatchdog:\n  stop_decel_mps2: 1\n",
                           "the sensing range is 10 m"));
}

TEST(CrossChecks, TheDrivesWatchRampsHeartbeatOffTheBench) {
  const std::string off = "can:\n  consumer_heartbeat_timeout_s: 0\n";
  EXPECT_TRUE(refused_with(off,
                           "can.consumer_heartbeat_timeout_s: found '0', allowed: above 0 with "
                           "CiA 402 drives off the bench (watchdog.on_bench false)"));
  EXPECT_TRUE(problems_of(off + "watchdog:\n  on_bench: true\n").empty());
  EXPECT_TRUE(problems_of("can:\n  protocol: signals\n  consumer_heartbeat_timeout_s: 0\n").empty())
      << "generic signal drives have no heartbeat to watch";
}

TEST(CrossChecks, TheDrivesOwnStopIsNoGentlerThanRamps) {
  EXPECT_TRUE(refused_with("can:\n  quick_stop_decel_mps2: 1.5\n",
                           "can.quick_stop_decel_mps2: found '1.5', allowed: at least "
                           "watchdog.stop_decel_mps2 (2)"));
  EXPECT_TRUE(refused_with("can:\n  quick_stop_decel_mps2: 7\n",
                           "can.quick_stop_decel_mps2: found '7', allowed: at most 6 (the "
                           "ceiling of platform sim-warthog)"));
  EXPECT_TRUE(problems_of("can:\n  quick_stop_decel_mps2: 2\n").empty());
  const std::string coast = "can:\n  quick_stop_option: disable\n";
  EXPECT_TRUE(refused_with(coast,
                           "can.quick_stop_option: found 'disable', allowed: 'quick_stop_ramp' or "
                           "'quick_stop_ramp_stay' off the bench"));
  EXPECT_TRUE(problems_of(coast + "watchdog:\n  on_bench: true\n").empty());
  EXPECT_TRUE(problems_of("can:\n  quick_stop_option: quick_stop_ramp_stay\n").empty());
}

TEST(CrossChecks, OptionalObjectsAreKnownNames) {
  EXPECT_TRUE(refused_with("can:\n  optional_objects: [quick_stop_decel, brakes]\n",
                           "can.optional_objects: found 'brakes', allowed: one of "
                           "'consumer_heartbeat' 'abort_connection'"));
  EXPECT_TRUE(
      refused_with("can:\n  optional_objects: [shutdown_option, shutdown_option]\n",
                   "can.optional_objects: found 'shutdown_option', allowed: each name once"));
  EXPECT_TRUE(
      problems_of("can:\n  optional_objects: [quick_stop_decel, abort_connection]\n").empty());
}

TEST(CrossChecks, AGoalTakenIsReachableBeforeItExpires) {
  // The default goal reach, 1000 m at 5 m/s: 200 s.
  EXPECT_TRUE(refused_with("watchdog:\n  goal_timeout_s: 60\n",
                           "watchdog.goal_timeout_s: found '60', allowed: 0 (never) or at least "
                           "200 s"));
  EXPECT_TRUE(problems_of("watchdog:\n  goal_timeout_s: 200\n").empty());
  EXPECT_TRUE(
      problems_of("watchdog:\n  goal_timeout_s: 60\ndds:\n  goal_max_distance_m: 100\n").empty());
}

TEST(ShippedRobotConfigs, ExpireGoalsAndRefuseFutureStampsAndSecondWriters) {
  for (const std::string robot : {"warthog", "husky"}) {
    const Settings s = load_settings_text(shipped(robot), robot);
    EXPECT_GT(s.watchdog.goal_timeout_s, 0.0) << robot;
    EXPECT_GT(s.dds.odom_max_future_skew_s, 0.0) << robot;
    EXPECT_EQ(s.dds.odom_writer_policy, OdomWriterPolicy::kFirstWriter) << robot;
    EXPECT_TRUE(platform_limits(s.platform).sets_every_key) << robot;
  }
}

}  // namespace
}  // namespace ramp::app
