// Hardware in the loop: the ramp binary as its own process, driven through
// UDP Velodyne packets, the CAN wheel protocol on the socket transport and
// DDS odometry / goal, in real time; all on loopback (CYCLONEDDS_URI from
// ctest). Wall-clock trials: the sanitizer builds skip them (their slowdown
// would turn a real-time trial into a lateness test).
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "app/sim/can_drives.hpp"
#include "app/sim/child_process.hpp"
#include "app/sim/experiment.hpp"
#include "app/sim/hil.hpp"
#include "app/sim/pipeline.hpp"
#include "app/sim/settings_yaml.hpp"
#include "app/sim/vehicle.hpp"
#include "sim_fixture.hpp"

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define RAMP_HIL_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define RAMP_HIL_SANITIZED 1
#endif
#endif

namespace ramp::sim {
namespace {

#ifdef RAMP_HIL_SANITIZED
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif

struct Bench {
  Scenario scenario = test::shipped("gentle10");
  app::Settings settings;
  HilOptions options;
  explicit Bench(const std::string& name) {
    const char* uri = std::getenv("CYCLONEDDS_URI");
    if (uri == nullptr) ADD_FAILURE() << "run through ctest: DDS must stay on loopback";
    options.cyclone_uri = uri == nullptr ? "" : uri;
    options.ramp_binary = RAMP_SIM_RAMP_BINARY;
    options.out_dir = ::testing::TempDir() + "/hil_" + name;
    std::filesystem::create_directories(options.out_dir);
    app::Settings robot =
        app::load_settings_file(std::string(RAMP_SOURCE_DIR) + "/" + scenario.robot_config);
    robot.planner.samples = 2048;  // light: the CI machine has two shared cores
    settings = hil_settings(pipeline_settings(robot, "ramp", 1.0), scenario, 1, options.out_dir);
  }
  HilResult run() {
    HilResult r = run_hil(scenario, settings, 1, "ramp", RAMP_SOURCE_DIR, options);
    std::printf("%s\n", trial_line(r.trial).c_str());
    std::printf(
        "ready after %.2f s; %llu steps, %llu late > 1 ms, lateness p99 %.3f ms, max %.1f "
        "ms; robot: '%s'\n",
        r.startup_s, static_cast<unsigned long long>(r.real_time.steps),
        static_cast<unsigned long long>(r.real_time.late_steps), r.real_time.lateness_p99_ms,
        r.real_time.lateness_max_ms, r.robot.state.c_str());
    for (const auto& [t, s] : r.robot_states) std::printf("  %6.2f s  %s\n", t, s.c_str());
    return r;
  }
};

TEST(SimHil, SettingsFileReadsBackUnchanged) {
  const Bench b("settings");
  const std::string text = settings_to_yaml(b.settings);
  EXPECT_EQ(app::describe_settings(app::load_settings_text(text)),
            app::describe_settings(b.settings));
}

TEST(SimHil, RampBinaryDrivesTheSimulatedWarthogToTheGoal) {
  if (kSanitized) GTEST_SKIP() << "real-time HIL trial: native build only";
  Bench b("trial");
  const HilResult r = b.run();
  ASSERT_TRUE(r.ready) << "the robot never came up: see " << b.options.out_dir << "/ramp.log";
  EXPECT_GT(r.packets_sent, 1000u);
  EXPECT_GT(r.robot.odom_accepted, 100u);
  EXPECT_GT(r.can_frames_received, 100u);
  EXPECT_EQ(r.trial.report.outcome, Outcome::kGoal) << "robot: " << r.robot.state;
  EXPECT_GT(r.trial.max_speed_mps, 1.0);
  EXPECT_EQ(r.ramp_exit, 0) << "ramp run did not shut down cleanly on SIGINT";
}

}  // namespace
}  // namespace ramp::sim
