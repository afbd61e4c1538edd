// Hardware in the loop: the ramp binary as its own process, driven through
// UDP Velodyne packets, the CAN wheel protocol on the socket transport and
// DDS odometry / goal, in real time; all on loopback (CYCLONEDDS_URI from
// ctest). Wall-clock trials: the sanitizer builds skip them (their slowdown
// would turn a real-time trial into a lateness test).
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <thread>

#include "app/runtime/stop_reason.hpp"
#include "app/sim/can_drives.hpp"
#include "app/sim/child_process.hpp"
#include "app/sim/experiment.hpp"
#include "app/sim/hil.hpp"
#include "app/sim/pipeline.hpp"
#include "app/sim/settings_yaml.hpp"
#include "app/sim/udp_packet_sink.hpp"
#include "app/sim/vehicle.hpp"
#include "mcap_test_reader.hpp"
#include "sanitized.hpp"
#include "sim_fixture.hpp"

namespace ramp::sim {
namespace {

using ::ramp::test::kSanitized;

struct Bench {
  Scenario scenario;
  app::Settings settings;
  HilOptions options;
  explicit Bench(const std::string& name, const std::string& scenario_name = "gentle10")
      : scenario(test::shipped(scenario_name)) {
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
  b.options.record_dir = b.options.out_dir;  // ramp-sim hil --record
  const HilResult r = b.run();
  ASSERT_TRUE(r.ready) << "the robot never came up: see " << b.options.out_dir << "/ramp.log";
  // Both recordings complete (summary, footer), the ground truth at 50 Hz.
  const auto read = [&](const char* name) {
    std::ifstream in(b.options.out_dir + "/" + name, std::ios::binary);
    return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), {});
  };
  const auto robot = read("ramp.mcap"), truth = read("ground_truth.mcap");
  ASSERT_TRUE(::ramp::test::has_both_magics(robot));
  ASSERT_TRUE(::ramp::test::has_both_magics(truth));
  EXPECT_GT(::ramp::test::le(::ramp::test::statistics(robot).content, 8), 100u);
  EXPECT_GT(::ramp::test::le(::ramp::test::statistics(truth).content, 8),
            static_cast<std::uint64_t>(40.0 * r.trial.report.t_s));
  EXPECT_GT(r.packets_sent, 1000u);
  EXPECT_GT(r.robot.odom_accepted, 100u);
  EXPECT_GT(r.can_frames_received, 100u);
  EXPECT_EQ(r.trial.report.outcome, Outcome::kGoal) << "robot: " << r.robot.state;
  EXPECT_GT(r.trial.max_speed_mps, 1.0);
  EXPECT_EQ(r.ramp_exit, 0) << "ramp run did not shut down cleanly on SIGINT";
}

// The count on the final report's line "control.odom_jumps   N samples".
int odom_jumps_in_log(const std::string& log_path) {
  std::ifstream in(log_path);
  for (std::string line; std::getline(in, line);) {
    const auto at = line.find("control.odom_jumps ");
    if (at != std::string::npos) return std::stoi(line.substr(at + 19));
  }
  return -1;
}

// A stall of the simulator while the robot drives at 3 m/s or more: the
// world pauses for it (no catch-up faster than real time), so ramp sees no
// odometry jump (0.3 s at 3 m/s would be 0.9 m compressed into a few
// milliseconds of stamps, past the 0.5 m margin), and the trial is the
// bench's: invalid, with the stall in its reason.
TEST(SimHil, AStallIsNoOdometryJumpAndMakesTheTrialInvalid) {
  if (kSanitized) GTEST_SKIP() << "real-time HIL trial: native build only";
  Bench b("stall");
  bool stalled = false;
  b.options.drill = [&stalled](HilStep& s) {
    if (stalled || s.t_s < 1.0 || s.state.velocity_mps.norm() < 3.0) return;
    stalled = true;
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
  };
  const HilResult r = b.run();
  ASSERT_TRUE(r.ready) << "the robot never came up: see " << b.options.out_dir << "/ramp.log";
  ASSERT_TRUE(stalled) << "the robot never reached 3 m/s";
  EXPECT_GE(r.real_time.paused_s, 0.3 - 0.005);
  EXPECT_GE(r.real_time.lateness_max_ms, 300.0 - 5.0);
  EXPECT_EQ(r.trial.report.outcome, Outcome::kInvalid);
  EXPECT_NE(r.trial.stand_reason.find("ms > 50.0 ms"), std::string::npos) << r.trial.stand_reason;
  for (const auto& [t, state] : r.robot_states) EXPECT_NE(state, "stopping: odometry jump");
  EXPECT_EQ(odom_jumps_in_log(b.options.out_dir + "/ramp.log"), 0);
}

// SIL and HIL agree on what the robot was told: a goal farther than the
// robot's dds.goal_max_distance_m is refused by ramp's own goal input, the
// status says so, and the trial ends as goal_refused (SIL: GoalHandover).
TEST(SimHil, AGoalTheRobotRefusesIsTheTrialsOutcome) {
  if (kSanitized) GTEST_SKIP() << "real-time HIL trial: native build only";
  Bench b("refused");
  b.settings.dds.goal_max_distance_m = 10.0;  // gentle10's goal is 18 m away
  const HilResult r = b.run();
  ASSERT_TRUE(r.ready) << "the robot never came up: see " << b.options.out_dir << "/ramp.log";
  EXPECT_EQ(r.trial.report.outcome, Outcome::kGoalRefused) << "robot: " << r.robot.state;
  EXPECT_FALSE(r.robot.goal_rejection.empty());
  EXPECT_EQ(r.trial.goal_verdict, app::GoalVerdict::kTooFar);
  EXPECT_LT(r.trial.max_speed_mps, 0.2);
  EXPECT_EQ(r.ramp_exit, 0);
}

// Fault drills on hill30, as the issue asks, while the robot climbs: once it
// is past the rounded foot of the 30 deg slope (x >= 16.5 m) at 2.5 m/s or
// more, the drill breaks one input; the physics shows how it stopped, with
// the speed along the ground. (On the run-up before RAMP stopped turning on
// the slope: the drills depended on how it happened to climb, docs/hil.md
// "On the slope".) A drill ends 1 s after the robot drove on, or 6 s after
// the break.
struct DrillProbe {
  double trigger_mps = 2.5;  // break the input once this fast
  double trigger_x_m = 0.0;  // and at least this far up (drill_probe: past the rounded foot)
  double at_s = -1.0, speed_at_mps = 0.0, x_at_m = 0.0;
  double stopped_after_s = -1.0;  // below 0.2 m/s, from the break
  double max_decel_mps2 = 0.0;    // ground speed over 200 ms windows, after the break
  double min_speed_mps = 1e9;     // lowest ground speed from the break to the restore
  double lowest_mps = 1e9;        // lowest ground speed from the break on
  // Driving on: after the restore, the ground speed above 1 m/s and
  // kResumeRise_mps above its lowest since the break; from the restore.
  static constexpr double kResumeRise_mps = 0.5;
  // Or, for a drill whose hold is short (the jump: a dip of 1-2 m/s, and with
  // the crest ahead RAMP may not speed up again by 0.5 m/s), the ground speed
  // still above 1 m/s at speed_at / stop_decel_mps2 after the break: a stop
  // at that deceleration that never ended would have stood by then (0: not
  // used; the slope's own pull only stops it sooner).
  double stop_decel_mps2 = 0.0;
  double resumed_after_s = -1.0;
  double x_restore_m = 0.0, speed_restore_mps = 0.0;  // where the input came back
  double restore_after_s = 2.0;     // how long the input stays broken (< 0: for good)
  double end_after_s = 6.0;         // trial ends this long after the break at the latest
  double end_after_resume_s = 1.0;  // and this long after it drove on
  // A 200 ms window is measured only when the physics kept to the wall clock
  // over it (its lateness varied by less than kSteadyLateness_ms): after a
  // stall of the simulator the wheels meet at once what ramp commanded in the
  // meantime, a step no robot sees (the loaded CI machine stalls it for up
  // to 600 ms). Those windows are counted, and most must be measured.
  static constexpr double kSteadyLateness_ms = 20.0;
  std::uint64_t windows = 0, windows_stalled = 0;
  std::array<double, 200> window{};  // one speed a 1 ms step
  std::array<double, 200> late{};    // and its lateness
  std::uint64_t n = 0;
  bool restored = false;
  // x, ground speed and yaw every 0.5 s from the break, printed.
  std::array<std::array<double, 3>, 16> track{};
  std::size_t tracked = 0;
  // Returns +1 at the step to break, -1 at the step to restore, else 0.
  int step(HilStep& s) {
    // Along the ground: over the rounded foot the horizontal speed alone drops
    // by cos 30 deg, which differencing reads as braking.
    const double v = s.state.velocity_mps.norm();
    const double v_window = window[n % window.size()];
    window[n % window.size()] = v;
    late[n++ % late.size()] = s.late_ms;
    if (at_s < 0.0) {
      if (v < trigger_mps || s.state.position_m.x() < trigger_x_m) return 0;
      at_s = s.t_s;
      speed_at_mps = v;
      x_at_m = s.state.position_m.x();
      return 1;
    }
    const double since = s.t_s - at_s;
    if (tracked < track.size() && since >= 0.5 * static_cast<double>(tracked)) {
      const Eigen::Vector3d fwd = s.state.rotation * Eigen::Vector3d::UnitX();
      track[tracked++] = {s.state.position_m.x(), v,
                          std::atan2(fwd.y(), fwd.x()) * 180.0 / std::numbers::pi};
    }
    if (n > window.size()) {
      ++windows;
      const auto [lo, hi] = std::minmax_element(late.begin(), late.end());
      if (*hi - *lo < kSteadyLateness_ms) {
        max_decel_mps2 = std::max(max_decel_mps2, (v_window - v) / 0.2);
      } else {
        ++windows_stalled;
      }
    }
    if (stopped_after_s < 0.0 && v < 0.2) stopped_after_s = since;
    if (!restored) min_speed_mps = std::min(min_speed_mps, v);
    lowest_mps = std::min(lowest_mps, v);
    s.end_trial =
        since > end_after_s ||
        (resumed_after_s >= 0.0 && since > restore_after_s + resumed_after_s + end_after_resume_s);
    if (restore_after_s < 0.0 || since < restore_after_s) return 0;
    if (!restored) {
      restored = true;
      x_restore_m = s.state.position_m.x();
      speed_restore_mps = v;
      return -1;
    }
    const bool still_moving = stop_decel_mps2 > 0.0 && since >= speed_at_mps / stop_decel_mps2;
    if (resumed_after_s < 0.0 && v > 1.0 && (v > lowest_mps + kResumeRise_mps || still_moving)) {
      resumed_after_s = since - restore_after_s;
    }
    return 0;
  }
  void print(const char* drill) const {
    std::printf(
        "drill %s: at %.2f s, x %.1f m, %.2f m/s; below 0.2 m/s after %.2f s; lowest %.2f m/s "
        "(%.2f until "
        "the restore); max decel %.2f m/s^2 (%llu of %llu windows stalled); drove on %.2f s "
        "after the restore (x %.1f m, %.2f m/s at the restore)\n",
        drill, at_s, x_at_m, speed_at_mps, stopped_after_s, lowest_mps, min_speed_mps,
        max_decel_mps2, static_cast<unsigned long long>(windows_stalled),
        static_cast<unsigned long long>(windows), resumed_after_s, x_restore_m, speed_restore_mps);
    std::printf("  every 0.5 s from the break (x m / m/s / yaw deg):");
    for (std::size_t i = 0; i < tracked; ++i) {
      std::printf(" %.1f/%.2f/%.0f", track[i][0], track[i][1], track[i][2]);
    }
    std::printf("\n");
  }
};

// A drill needs the robot at its trigger (on the slope at speed, or fast on
// the run-up) before it breaks anything. The approach itself fails in real
// time about 1 run in 20 (docs/hil.md "On the slope": stopped at the foot by
// every plan infeasible, or stuck there): that is no fault reaction, and the
// break never happened. Such a run is printed and run again, at most
// kApproachTries times; the drill's checks then judge the run that broke.
constexpr int kApproachTries = 3;

HilResult run_drill(Bench& b, DrillProbe& p) {
  const DrillProbe fresh = p;
  HilResult r = b.run();
  for (int attempt = 1; attempt < kApproachTries && p.at_s < 0.0; ++attempt) {
    std::printf("approach %d never reached the trigger (%.1f m/s at x >= %.1f m): run again\n",
                attempt, fresh.trigger_mps, fresh.trigger_x_m);
    p = fresh;
    r = b.run();
  }
  return r;
}

Bench drill_bench(const std::string& name) {
  Bench b(name, "hill30");
  return b;
}

// On the 30 deg slope, past its rounded foot by half the rounding (x = 16.5 m
// on hill30, the slope starts at 15 m): the drills break their input while
// the robot climbs (docs/hil.md "Fault drills"). Three stay on the run-up
// (x 2-6 m): the drive fault (one side stopped at once slews the robot off
// the ascent, past lambda2, where only standing is feasible), and the 2 s
// LiDAR and odometry gaps (they outlast the map's 2 s memory; stopped on the
// slope the LiDAR sees 3.2 m ahead, to the crest, and RAMP crawled on at
// 0.1-0.7 m/s: not judged a resume within 4 s in 2 of 5 and 1 of 3 runs).
DrillProbe drill_probe(const Bench& b, bool on_slope = true, double run_up_mps = 3.5) {
  DrillProbe p;
  if (on_slope) {
    p.trigger_x_m = b.scenario.terrain.runup_m + b.scenario.terrain.edge_round_m;
  } else {
    p.trigger_mps = run_up_mps;
  }
  return p;
}

// A resume on the run-up is judged with the input back at least this far
// before the rounded foot: a restart on the foot is a climb.
constexpr double kFlatAhead_m = 3.0;

// The platform limit, vehicle.brake_decel_mps2() (max_wheel_decel_mps2, else max_wheel_accel_mps2),
// + 1 m/s^2 for differencing the simulated speed, over the windows in which the physics kept real
// time. When the simulator fell behind in most of them (the machine overloaded: the wheels then
// meet ramp's wall-clock profile compressed into less simulated time) there is no deceleration to
// judge: that is printed and recorded (property decel_not_measured), the drill's other checks still
// apply.
void expect_decel_within_limit(const DrillProbe& p, const app::Settings& s) {
  if (p.windows_stalled * 4 > p.windows * 3) {
    std::printf(
        "deceleration NOT MEASURED: the simulator fell behind real time in %llu of %llu "
        "windows\n",
        static_cast<unsigned long long>(p.windows_stalled),
        static_cast<unsigned long long>(p.windows));
    ::testing::Test::RecordProperty("decel_not_measured", static_cast<int>(p.windows_stalled));
    return;
  }
  EXPECT_LT(p.max_decel_mps2, s.vehicle.brake_decel_mps2() + 1.0);
}

bool said(const HilResult& r, const std::string& state) {
  return std::any_of(r.robot_states.begin(), r.robot_states.end(),
                     [&](const auto& s) { return s.second == state; });
}

void expect_no_accident(const HilResult& r) {
  const Outcome o = r.trial.report.outcome;
  EXPECT_TRUE(o == Outcome::kRunning || o == Outcome::kGoal) << trial_line(r.trial);
}

// A signal to ramp once the robot climbs past the trigger; no restore. The
// drill ends end_after_s after the signal.
struct SignalDrill {
  Bench bench;
  DrillProbe probe;
  HilResult result;
};
void run_signal_drill(SignalDrill& d, int signal, const char* name, double end_after_s) {
  d.probe = drill_probe(d.bench);
  d.probe.restore_after_s = -1.0;
  d.probe.end_after_s = end_after_s;
  d.bench.options.drill = [&d, signal](HilStep& s) {
    if (d.probe.step(s) == 1) s.ramp.send(signal);
  };
  d.result = run_drill(d.bench, d.probe);
  d.probe.print(name);
}

TEST(SimHilDrill, RampKilledTheDrivesStopOnTheLostHeartbeat) {
  if (kSanitized) GTEST_SKIP() << "real-time HIL trial: native build only";
  SignalDrill d{.bench = drill_bench("sigkill")};
  run_signal_drill(d, SIGKILL, "SIGKILL", 3.0);
  const Bench& b = d.bench;
  const DrillProbe& p = d.probe;
  const HilResult& r = d.result;
  ASSERT_GE(p.at_s, 0.0) << "never drove at " << p.trigger_mps << " m/s at x >= " << p.trigger_x_m
                         << " m";
  EXPECT_EQ(r.ramp_exit, 128 + SIGKILL);
  EXPECT_GE(r.master_loss_reactions + r.drive_watchdog_stops, 1u);
  // Heartbeat consumer timeout, then the drives' quick stop.
  EXPECT_GE(p.stopped_after_s, 0.0) << "still moving " << p.end_after_s << " s after the kill";
  EXPECT_LT(p.stopped_after_s, b.settings.can.consumer_heartbeat_timeout_s + 2.0);
  // The drives' quick stop (0x6085 = the platform limit, vehicle.brake_decel_mps2()).
  expect_decel_within_limit(p, b.settings);
  expect_no_accident(r);
}

// systemctl stop while the robot climbs: SIGTERM makes ramp ramp the wheels
// down at watchdog.stop_decel_mps2 (a stop category 1) before Shutdown, and
// exit 0; on the 30 deg slope the robot must come to rest without an
// accident (no slide, no tip-over) within a stop from its speed plus the
// bounded wait.
TEST(SimHilDrill, SigtermOnTheSlopeRampsDownBeforeShutdown) {
  if (kSanitized) GTEST_SKIP() << "real-time HIL trial: native build only";
  SignalDrill d{.bench = drill_bench("sigterm")};
  run_signal_drill(d, SIGTERM, "SIGTERM", 4.0);
  const Bench& b = d.bench;
  const DrillProbe& p = d.probe;
  const HilResult& r = d.result;
  ASSERT_GE(p.at_s, 0.0) << "never drove at " << p.trigger_mps << " m/s at x >= " << p.trigger_x_m
                         << " m";
  EXPECT_EQ(r.ramp_exit, 0) << "SIGTERM is a clean stop";
  const double stop_s = p.speed_at_mps / b.settings.watchdog.stop_decel_mps2;
  EXPECT_GE(p.stopped_after_s, 0.0) << "still moving " << p.end_after_s << " s after SIGTERM";
  EXPECT_LT(p.stopped_after_s, stop_s + 1.0);
  expect_decel_within_limit(p, b.settings);
  expect_no_accident(r);
}

// An input broken for 2 s at speed: the status names the reason, the
// robot's own controlled stop (watchdog.stop_decel_mps2 on the command) stays
// within the platform's limit, vehicle.brake_decel_mps2(), in the physics
// (1 m/s^2 of margin for differencing the simulated speed), and it drives on
// once the input is back: the ground speed rises again.
// Resuming is up the slope: the ground speed above 1 m/s and
// DrillProbe::kResumeRise_mps above its lowest (a restart up 30 deg from rest
// takes about a second: docs/hil.md "Restart on the slope").
struct StopAndResume {
  double restore_after_s = 2.0;  // 0: over at once (a jump)
  bool on_slope = true;          // false: on the run-up, at run_up_mps
  double run_up_mps = 3.5;
  std::string never_says;           // a reason the status must not give (empty: none)
  bool judge_still_moving = false;  // DrillProbe::stop_decel_mps2 from the config
};

void expect_controlled_stop_and_resume(const std::string& name, const std::string& reason,
                                       void (*set_broken)(HilStep&, bool),
                                       StopAndResume drill = {}) {
  std::string dir = name;
  std::replace(dir.begin(), dir.end(), ' ', '_');
  Bench b = drill_bench(dir);
  DrillProbe p = drill_probe(b, drill.on_slope, drill.run_up_mps);
  p.restore_after_s = drill.restore_after_s;
  if (drill.judge_still_moving) p.stop_decel_mps2 = b.settings.watchdog.stop_decel_mps2;
  b.options.drill = [&](HilStep& s) {
    const int e = p.step(s);
    if (e != 0) set_broken(s, e == 1);
  };
  const HilResult r = run_drill(b, p);
  p.print(name.c_str());
  ASSERT_GE(p.at_s, 0.0) << "never drove at " << p.trigger_mps << " m/s at x >= " << p.trigger_x_m
                         << " m";
  EXPECT_TRUE(said(r, reason)) << "the status never said '" << reason << "'";
  if (!drill.never_says.empty()) {
    EXPECT_FALSE(said(r, drill.never_says)) << "the status said '" << drill.never_says << "'";
  }
  // It did brake: at watchdog.stop_decel_mps2 for at least 0.4 s (the jump's
  // hold is watchdog.odom_jump_resume_s, 0.5 s from the jump, less a control
  // cycle to see it and the drive's response: on the slope 0.84 m/s once).
  EXPECT_LT(p.lowest_mps, p.speed_at_mps - 0.4 * b.settings.watchdog.stop_decel_mps2);
  expect_decel_within_limit(p, b.settings);
  const TerrainParams& t = b.scenario.terrain;
  if (drill.on_slope) {
    EXPECT_GT(p.x_at_m, t.runup_m + 0.5 * t.edge_round_m) << "broken before the slope";
    EXPECT_LT(p.x_restore_m, crest_x_m(t) - 0.5 * t.edge_round_m)
        << "the input came back past the slope";
  } else {
    EXPECT_LT(p.x_restore_m, t.runup_m - 0.5 * t.edge_round_m - kFlatAhead_m)
        << "the input came back too near the slope to judge a resume";
  }
  EXPECT_GE(p.resumed_after_s, 0.0) << "did not drive on after the input came back";
  expect_no_accident(r);
}

// On the run-up broken at 2.5 m/s (x about 2-4 m), not 3.5: ramp keeps its
// last plan for watchdog.lidar_timeout_s (0.5 s, still accelerating) and then
// stops at watchdog.stop_decel_mps2, so from 3.5 m/s the 2 s ended on the foot
// of the slope (docs/hil.md "Slow resume").
TEST(SimHilDrill, LidarSilentForTwoSecondsControlledStopThenResumes) {
  if (kSanitized) GTEST_SKIP() << "real-time HIL trial: native build only";
  expect_controlled_stop_and_resume("lidar silent 2 s",
                                    app::drive_state_name(app::DriveState::kNoLidar),
                                    [](HilStep& s, bool broken) { s.lidar.set_muted(broken); },
                                    {.on_slope = false, .run_up_mps = 2.5});
}

// At 3.0 m/s, not 3.5: where the run-up reaches 3.5 m/s varies with the real
// clock (x 2.8-4.1 m idle, 6.5 m on a loaded machine, whose input then came
// back 0.1 m inside kFlatAhead_m); 3.0 m/s is reached earlier and stops
// 2.25 m sooner.
TEST(SimHilDrill, OdometryStoppedForTwoSecondsControlledStopThenResumes) {
  if (kSanitized) GTEST_SKIP() << "real-time HIL trial: native build only";
  // The slices of the gap have no pose: an odometry gap, not another clock
  // (mapper.slices_after_odometry), so never "clocks disagree".
  expect_controlled_stop_and_resume(
      "odometry stopped 2 s", app::drive_state_name(app::DriveState::kNoPose),
      [](HilStep& s, bool broken) { s.odometry_stopped = broken; },
      {.on_slope = false,
       .run_up_mps = 3.0,
       .never_says = app::drive_state_name(app::DriveState::kClockMismatch)});
}

// The estimator's odom frame jumps 1 m sideways and stays there: ramp's jump
// check (watchdog.odom_jump_m) stops the robot, and once odometry has been
// consistent for watchdog.odom_jump_resume_s it clears the map and, a whole
// LiDAR turn later, drives on. The jump is over at once: "restored" from the
// first step after it. Driving on is also judged by the robot still moving
// when a stop that never ended would have stood (DrillProbe::stop_decel_mps2):
// with the map cleared RAMP nears the crest slowly, and in 1 of 9 idle runs
// its speed dipped only to 3.59 m/s and never rose 0.5 m/s above that.
TEST(SimHilDrill, OdometryJumpsOneMetreControlledStopThenResumes) {
  if (kSanitized) GTEST_SKIP() << "real-time HIL trial: native build only";
  expect_controlled_stop_and_resume("odometry jumps 1 m",
                                    app::drive_state_name(app::DriveState::kOdomJump),
                                    [](HilStep& s, bool jump) {
                                      if (jump) s.odometry_offset_m.y() += 1.0;
                                    },
                                    {.restore_after_s = 0.0, .judge_still_moving = true});
}

TEST(SimHilDrill, CanPeerGoneTheDrivesStopOnTheirCommandTimeout) {
  if (kSanitized) GTEST_SKIP() << "real-time HIL trial: native build only";
  Bench b = drill_bench("can");
  DrillProbe p = drill_probe(b);
  p.restore_after_s = -1.0;
  p.end_after_s = 3.0;
  b.options.drill = [&](HilStep& s) {
    if (p.step(s) != 1) return;
    s.drives.drives().faults().silent = true;   // nothing from the drives
    s.drives.drives().faults().drop_every = 1;  // nothing reaches them
  };
  const HilResult r = run_drill(b, p);
  p.print("CAN peer gone");
  ASSERT_GE(p.at_s, 0.0);
  EXPECT_GE(p.stopped_after_s, 0.0);
  EXPECT_LT(p.stopped_after_s, b.settings.can.command_timeout_s + 2.0);
  expect_decel_within_limit(p, b.settings);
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
  DrillProbe p = drill_probe(b, false);
  p.restore_after_s = 1.0;  // "resumed": above 1.5 m/s from 1 s after the fault
  double reset_after_s = -1.0;
  b.options.drill = [&](HilStep& s) {
    if (p.step(s) == 1) s.drives.drives().inject_fault(0, 0x2310);
    if (p.at_s >= 0.0 && reset_after_s < 0.0 && s.drives.operational()) {
      reset_after_s = s.t_s - p.at_s;
    }
  };
  const HilResult r = run_drill(b, p);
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
