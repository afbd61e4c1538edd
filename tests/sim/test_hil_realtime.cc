// The HIL bench's real-time pieces without a trial: the physics pacer that
// pauses the world after a stall instead of catching up (so no odometry
// stamp interval is ever shorter than the simulated one), the verdict that
// makes a late trial `invalid`, the physics thread's placement, the summary
// that keeps invalid trials out of the robot's rates, and the --target-*
// command line.
#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "app/config/settings.hpp"
#include "app/sim/hil.hpp"
#include "app/sim/hil_realtime.hpp"
#include "app/sim/options.hpp"
#include "app/sim/summary.hpp"
#include "app/sim/trial_files.hpp"
#include "sim_fixture.hpp"

namespace ramp::sim {
namespace {

namespace fs = std::filesystem;

TEST(HilRealTime, AStallPausesTheWorldAndStampsNeverCompressTime) {
  constexpr double kStep_s = 0.001, kCatchUp_s = 0.010;
  PhysicsPacer pacer(kStep_s, kCatchUp_s);
  const double first_stamp_s = pacer.sensor_stamp_s(0.0);
  double t_s = 0.0, prev_stamp_s = first_stamp_s;
  float worst_ms = 0.0f;
  for (int k = 1; k <= 40; ++k) {
    if (k == 20) std::this_thread::sleep_for(std::chrono::milliseconds(40));  // a stall
    worst_ms = std::max(worst_ms, pacer.wait_next());
    t_s += kStep_s;
    const double stamp_s = pacer.sensor_stamp_s(t_s);
    // The robot's odometry jump check allows motion over the stamps' interval:
    // it must never be shorter than the simulated time that passed (less the
    // 0.24 us a double holds of a system time now).
    EXPECT_GE(stamp_s - prev_stamp_s, kStep_s - 1e-6) << "step " << k;
    prev_stamp_s = stamp_s;
  }
  EXPECT_GE(worst_ms, 40.0f - 1.0f);
  // The stall (at least 40 ms, far past the 10 ms catch-up) paused the world.
  EXPECT_GE(pacer.paused_s(), 0.040 - 0.002);
  // The sensor clock: the system time at the start, simulated time and the
  // pauses since.
  EXPECT_NEAR(pacer.sensor_stamp_s(t_s) - first_stamp_s, t_s + pacer.paused_s(), 1e-6);
}

TEST(HilRealTime, LatenessPastEitherLimitMakesTheTrialInvalid) {
  const RealTimeLimits limits{.max_p99_ms = 5.0, .max_late_ms = 50.0};
  RealTimeStats s;
  s.lateness_p99_ms = 0.4;
  s.lateness_max_ms = 7.9;
  EXPECT_EQ(real_time_verdict(s, limits), "");
  s.lateness_p99_ms = 12.5;
  EXPECT_EQ(real_time_verdict(s, limits), "physics late: p99 12.50 ms > 5.0 ms");
  s.lateness_p99_ms = 0.4;
  s.lateness_max_ms = 95.0;
  s.stalls = 2;
  s.paused_s = 0.19;
  EXPECT_EQ(real_time_verdict(s, limits),
            "physics late: max 95.0 ms > 50.0 ms (2 stalls, world paused 0.190 s)");
}

TEST(HilRealTime, ALateTrialIsTheBenchsOutcomeWithTheFigures) {
  HilResult h;
  h.trial.scenario = "hill30";
  h.trial.pipeline = "ramp";
  h.trial.report.outcome = Outcome::kGoal;
  h.real_time.lateness_p99_ms = 0.3;
  judge_real_time({}, h);
  EXPECT_EQ(h.trial.report.outcome, Outcome::kGoal);  // within the limits: the robot's
  h.real_time.lateness_p99_ms = 12.5;
  judge_real_time({}, h);
  EXPECT_EQ(h.trial.report.outcome, Outcome::kInvalid);
  EXPECT_EQ(h.trial.stand_reason, "physics late: p99 12.50 ms > 5.0 ms (the robot's trial: goal)");
  EXPECT_NE(trial_line(h.trial).find(": invalid at "), std::string::npos) << trial_line(h.trial);
  const std::string row = trials_csv_row(h.trial, nullptr, {});
  EXPECT_NE(row.find(",invalid,"), std::string::npos) << row;
  EXPECT_NE(row.find("physics late: p99 12.50 ms > 5.0 ms"), std::string::npos) << row;
}

TEST(HilRealTime, StatsCountStallsAsEpisodes) {
  std::vector<float> late = {0.1f, 0.2f, 12.0f, 30.0f, 0.3f, 0.1f, 11.0f, 0.2f, 2.0f, 0.1f};
  const RealTimeStats s = real_time_stats(late, 10.0, 20.0, 0.5);
  EXPECT_EQ(s.steps, 10u);
  EXPECT_EQ(s.late_steps, 4u);  // > 1 ms
  EXPECT_EQ(s.stalls, 2u);      // 12, 30 | 11
  EXPECT_FLOAT_EQ(s.lateness_max_ms, 30.0f);
  EXPECT_DOUBLE_EQ(s.sim_per_wall, 0.5);
  EXPECT_DOUBLE_EQ(s.paused_s, 0.5);
}

TEST(HilRealTime, PhysicsRunsAboveRampsHighestPriority) {
  app::RuntimeParams ramp;
  ramp.planner_priority = 80;
  ramp.lidar_priority = 85;
  ramp.mapper_priority = 70;
  EXPECT_EQ(physics_placement_above({}, ramp).fifo_priority, 86);
  ramp.lidar_priority = 99;
  EXPECT_EQ(physics_placement_above({}, ramp).fifo_priority, 99);  // the highest there is
  // Given values stay as given.
  const PhysicsPlacement given = physics_placement_above({.fifo_priority = 0, .cpu = -1}, ramp);
  EXPECT_EQ(given.fifo_priority, 0);
  EXPECT_EQ(given.cpu, -1);
}

TEST(HilRealTime, PlacementAppliesToTheThreadAndIsGivenBack) {
  int policy_before = -1;
  sched_param param_before{};
  ASSERT_EQ(pthread_getschedparam(pthread_self(), &policy_before, &param_before), 0);
  {
    const ScopedPhysicsPlacement placement({.fifo_priority = 10, .cpu = 0});
    int policy = -1;
    sched_param param{};
    ASSERT_EQ(pthread_getschedparam(pthread_self(), &policy, &param), 0);
    if (placement.fifo()) {
      EXPECT_EQ(policy, SCHED_FIFO);
      EXPECT_EQ(param.sched_priority, 10);
      EXPECT_EQ(placement.note(), "SCHED_FIFO 10 on CPU 0");
    } else {  // no CAP_SYS_NICE here: it says so and goes on
      EXPECT_EQ(policy, policy_before);
      EXPECT_NE(placement.note().find("refused"), std::string::npos) << placement.note();
    }
  }
  int policy_after = -1;
  sched_param param_after{};
  ASSERT_EQ(pthread_getschedparam(pthread_self(), &policy_after, &param_after), 0);
  EXPECT_EQ(policy_after, policy_before);
  EXPECT_EQ(param_after.sched_priority, param_before.sched_priority);
}

TEST(HilRealTime, InvalidTrialsAreNeitherSuccessNorFailure) {
  const fs::path dir = fs::path(::testing::TempDir()) / "hil_invalid_summary";
  fs::create_directories(dir);
  std::ofstream csv(dir / "trials.csv");
  csv << trials_csv_header({}) << "\n";
  const auto row = [&](int seed, const char* outcome) {
    csv << "hill30,ramp," << seed << "," << outcome << ","
        << (std::string(outcome) == "goal" ? "20" : "") << ",2.5,4,,,1.5,,,"
        << "3,20,1,2,1,2,20,20,1,,10,0,physics late\n";
  };
  row(1, "goal");
  row(2, "invalid");
  row(3, "collision");
  row(4, "invalid");
  csv.close();
  const std::string md = write_summary(dir.string(), "hill30", {"ramp"});
  // Two trials counted (one success, one collision); the invalid ones apart.
  EXPECT_NE(md.find("| ramp | 2 | 50%"), std::string::npos) << md;
  EXPECT_NE(md.find("2 invalid trials"), std::string::npos) << md;
}

TEST(HilRealTime, TargetOptions) {
  const Options o =
      parse_options({"hil", "--scenario", "s.yaml", "--target-lidar", "10.0.0.2:2368",
                     "--target-can", "can0", "--target-dds", "c.xml", "--max-p99-late-ms", "3",
                     "--physics-priority", "0", "--ramp-rt", "off"});
  EXPECT_EQ(o.target_lidar_address, "10.0.0.2");
  EXPECT_EQ(o.target_lidar_port, 2368);
  EXPECT_EQ(o.target_can, "can0");
  EXPECT_EQ(o.target_dds, "c.xml");
  EXPECT_DOUBLE_EQ(o.max_p99_late_ms, 3.0);
  EXPECT_EQ(o.physics_priority, 0);
  EXPECT_FALSE(o.physics_cpu.has_value());
  EXPECT_EQ(o.ramp_rt, app::RtMode::kOff);
  EXPECT_EQ(parse_options({"hil", "--scenario", "s"}).ramp_rt, app::RtMode::kBestEffort);
  EXPECT_THROW(parse_options({"hil", "--scenario", "s", "--target-lidar", "10.0.0.2"}),
               app::ConfigError);
  EXPECT_THROW(parse_options({"hil", "--scenario", "s", "--target-can", "can0"}), app::ConfigError);
  EXPECT_THROW(parse_options({"hil", "--scenario", "s", "--target-lidar", "10.0.0.2:1",
                              "--target-can", "can0", "--target-can-socket", "/tmp/x"}),
               app::ConfigError);
}

TEST(HilRealTime, TargetSettingsAreWhatTheRemoteRobotRuns) {
  const Scenario scenario = test::shipped("gentle10");
  const app::Settings robot =
      app::load_settings_file(std::string(RAMP_SOURCE_DIR) + "/" + scenario.robot_config);
  const HilTarget target{
      .lidar_address = "127.0.0.1", .lidar_port = 40100, .can_interface = "can7"};
  const app::Settings h = hil_target_settings(robot, scenario, 1, ::testing::TempDir(), target);
  EXPECT_EQ(h.lidar.data_port, 40100);
  EXPECT_EQ(h.lidar.position_port, 40101);
  EXPECT_EQ(h.lidar.bind_address, "0.0.0.0");
  ASSERT_EQ(h.lidar.allowed_sources.size(), 1u);
  EXPECT_EQ(h.lidar.allowed_sources[0], "127.0.0.1");  // the bench's address towards it
  EXPECT_EQ(h.can.transport, hal::CanTransportKind::kSocketCan);
  EXPECT_EQ(h.can.interface, "can7");
  EXPECT_EQ(h.dds.domain_id, robot.dds.domain_id);
  EXPECT_THROW(hil_target_settings(robot, scenario, 1, ::testing::TempDir(),
                                   {.lidar_address = "127.0.0.1", .lidar_port = 65535}),
               std::invalid_argument);
}

}  // namespace
}  // namespace ramp::sim
