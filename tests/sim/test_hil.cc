// Hardware in the loop: the ramp binary as its own process, driven through
// UDP Velodyne packets, the CAN wheel protocol on the socket transport and
// DDS odometry / goal, in real time; all on loopback (CYCLONEDDS_URI from
// ctest). Wall-clock trials: the sanitizer builds skip them (their slowdown
// would turn a real-time trial into a lateness test).
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "app/runtime/stop_reason.hpp"
#include "app/sim/can_drives.hpp"
#include "app/sim/child_process.hpp"
#include "app/sim/experiment.hpp"
#include "app/sim/hil.hpp"
#include "app/sim/pipeline.hpp"
#include "app/sim/settings_yaml.hpp"
#include "app/sim/udp_packet_sink.hpp"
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

// Fault drills: on a longer gentle10 (goal 40 m out on the plateau), once
// the robot drives at speed the drill breaks one input; the physics shows
// how it stopped. (RAMP does not climb hill30 yet: docs/sim.md "Measured".)
struct DrillProbe {
  double trigger_mps = 2.5;  // break the input once this fast
  double at_s = -1.0, speed_at_mps = 0.0;
  double stopped_after_s = -1.0;     // below 0.2 m/s, from the break
  double max_decel_mps2 = 0.0;       // ground speed over 200 ms windows, after the break
  double min_speed_mps = 1e9;        // lowest ground speed from the break to the restore
  double resumed_after_s = -1.0;     // above 1.5 m/s again, from the restore
  double restore_after_s = 2.0;      // how long the input stays broken (< 0: for good)
  double end_after_s = 6.0;          // trial ends this long after the break
  std::array<double, 200> window{};  // one speed a 1 ms step
  std::uint64_t n = 0;
  bool restored = false;
  // Returns +1 at the step to break, -1 at the step to restore, else 0.
  int step(HilStep& s) {
    const double v = s.state.velocity_mps.head<2>().norm();  // horizontal: not the pitching
    const double v_window = window[n % window.size()];
    window[n++ % window.size()] = v;
    if (at_s < 0.0) {
      if (v < trigger_mps) return 0;
      at_s = s.t_s;
      speed_at_mps = v;
      return 1;
    }
    const double since = s.t_s - at_s;
    if (n > window.size()) max_decel_mps2 = std::max(max_decel_mps2, (v_window - v) / 0.2);
    if (stopped_after_s < 0.0 && v < 0.2) stopped_after_s = since;
    if (!restored) min_speed_mps = std::min(min_speed_mps, v);
    s.end_trial = since > end_after_s;
    if (restore_after_s >= 0.0 && since >= restore_after_s) {
      if (resumed_after_s < 0.0 && v > 1.5) resumed_after_s = since - restore_after_s;
      if (!restored) {
        restored = true;
        return -1;
      }
    }
    return 0;
  }
  void print(const char* drill) const {
    std::printf(
        "drill %s: at %.2f s, %.2f m/s; below 0.2 m/s after %.2f s; lowest %.2f m/s until the "
        "restore; max decel %.2f m/s^2; resumed %.2f s after the restore\n",
        drill, at_s, speed_at_mps, stopped_after_s, min_speed_mps, max_decel_mps2, resumed_after_s);
  }
};

Bench drill_bench(const std::string& name) {
  Bench b(name);
  b.scenario.terrain.plateau_m = 40.0;
  b.scenario.goal.x_m = 40.0;
  b.scenario.outcome.time_limit_s = 40.0;
  return b;
}

bool said(const HilResult& r, const std::string& state) {
  return std::any_of(r.robot_states.begin(), r.robot_states.end(),
                     [&](const auto& s) { return s.second == state; });
}

void expect_no_accident(const HilResult& r) {
  const Outcome o = r.trial.report.outcome;
  EXPECT_TRUE(o == Outcome::kRunning || o == Outcome::kGoal) << trial_line(r.trial);
}

TEST(SimHilDrill, RampKilledTheDrivesStopOnTheLostHeartbeat) {
  if (kSanitized) GTEST_SKIP() << "real-time HIL trial: native build only";
  Bench b = drill_bench("sigkill");
  DrillProbe p;
  p.restore_after_s = -1.0;
  p.end_after_s = 3.0;
  b.options.drill = [&](HilStep& s) {
    if (p.step(s) == 1) s.ramp.send(SIGKILL);
  };
  const HilResult r = b.run();
  p.print("SIGKILL");
  ASSERT_GE(p.at_s, 0.0) << "never drove at " << p.trigger_mps << " m/s";
  EXPECT_EQ(r.ramp_exit, 128 + SIGKILL);
  EXPECT_GE(r.master_loss_reactions + r.drive_watchdog_stops, 1u);
  // Heartbeat consumer timeout, then the drives' quick stop.
  EXPECT_GE(p.stopped_after_s, 0.0) << "still moving " << p.end_after_s << " s after the kill";
  EXPECT_LT(p.stopped_after_s, b.settings.can.consumer_heartbeat_timeout_s + 2.0);
  // The drives' quick stop (0x6085 = the platform limit, vehicle.max_wheel_accel_mps2).
  EXPECT_LT(p.max_decel_mps2, b.settings.vehicle.max_wheel_accel_mps2 + 1.0);
  expect_no_accident(r);
}

// An input broken for 2 s at speed: the status names the reason, the
// robot's own controlled stop (watchdog.stop_decel_mps2 on the command) stays
// within the platform's limit, vehicle.max_wheel_accel_mps2, in the physics
// (1 m/s^2 of margin for differencing the simulated speed), and it drives on
// once the input is back.
void expect_controlled_stop_and_resume(const std::string& name, const std::string& reason,
                                       void (*set_broken)(HilStep&, bool)) {
  Bench b = drill_bench(name);
  DrillProbe p;
  b.options.drill = [&](HilStep& s) {
    const int e = p.step(s);
    if (e != 0) set_broken(s, e == 1);
  };
  const HilResult r = b.run();
  p.print((name + " broken 2 s").c_str());
  ASSERT_GE(p.at_s, 0.0) << "never drove at " << p.trigger_mps << " m/s";
  EXPECT_TRUE(said(r, reason)) << "the status never said '" << reason << "'";
  EXPECT_LT(p.max_decel_mps2, b.settings.vehicle.max_wheel_accel_mps2 + 1.0);
  EXPECT_GE(p.resumed_after_s, 0.0) << "did not drive on after the input came back";
  expect_no_accident(r);
}

TEST(SimHilDrill, LidarSilentForTwoSecondsControlledStopThenResumes) {
  if (kSanitized) GTEST_SKIP() << "real-time HIL trial: native build only";
  expect_controlled_stop_and_resume("lidar", app::drive_state_name(app::DriveState::kNoLidar),
                                    [](HilStep& s, bool broken) { s.lidar.set_muted(broken); });
}

TEST(SimHilDrill, OdometryStoppedForTwoSecondsControlledStopThenResumes) {
  if (kSanitized) GTEST_SKIP() << "real-time HIL trial: native build only";
  expect_controlled_stop_and_resume("odometry", app::drive_state_name(app::DriveState::kNoPose),
                                    [](HilStep& s, bool broken) { s.odometry_stopped = broken; });
}

TEST(SimHilDrill, CanPeerGoneTheDrivesStopOnTheirCommandTimeout) {
  if (kSanitized) GTEST_SKIP() << "real-time HIL trial: native build only";
  Bench b = drill_bench("can");
  DrillProbe p;
  p.restore_after_s = -1.0;
  p.end_after_s = 3.0;
  b.options.drill = [&](HilStep& s) {
    if (p.step(s) != 1) return;
    s.drives.drives().faults().silent = true;   // nothing from the drives
    s.drives.drives().faults().drop_every = 1;  // nothing reaches them
  };
  const HilResult r = b.run();
  p.print("CAN peer gone");
  ASSERT_GE(p.at_s, 0.0);
  EXPECT_GE(p.stopped_after_s, 0.0);
  EXPECT_LT(p.stopped_after_s, b.settings.can.command_timeout_s + 2.0);
  EXPECT_LT(p.max_decel_mps2, b.settings.vehicle.max_wheel_accel_mps2 + 1.0);
  EXPECT_GE(r.master_loss_reactions + r.drive_watchdog_stops, 1u);
  // The reason comes from the runtime's own table (stop_reason.hpp).
  EXPECT_TRUE(said(r, app::drive_state_name(app::DriveState::kCanDown)));
  expect_no_accident(r);
}

// A drive faults (EMCY 0x2310, over-current) and stops its wheel on its own:
// ramp's automatic fault reset (can.fault_reset) must bring it back to
// Operation Enabled and the robot drive on, with no accident. One side
// braking alone is no controlled stop: its deceleration is printed only.
TEST(SimHilDrill, DriveFaultResetByRampAndDrivesOn) {
  if (kSanitized) GTEST_SKIP() << "real-time HIL trial: native build only";
  Bench b = drill_bench("fault");
  DrillProbe p;
  p.restore_after_s = 1.0;  // "resumed": above 1.5 m/s from 1 s after the fault
  double reset_after_s = -1.0;
  b.options.drill = [&](HilStep& s) {
    if (p.step(s) == 1) s.drives.drives().inject_fault(0, 0x2310);
    if (p.at_s >= 0.0 && reset_after_s < 0.0 && s.drives.operational()) {
      reset_after_s = s.t_s - p.at_s;
    }
  };
  const HilResult r = b.run();
  p.print("drive fault");
  std::printf("faulted drive back in Operation Enabled after %.3f s\n", reset_after_s);
  ASSERT_GE(p.at_s, 0.0);
  EXPECT_GE(reset_after_s, 0.0) << "ramp never cleared the drive fault";
  EXPECT_LT(reset_after_s, 2.0);
  EXPECT_GE(p.resumed_after_s, 0.0) << "did not drive on after the fault reset";
  expect_no_accident(r);
}

}  // namespace
}  // namespace ramp::sim
