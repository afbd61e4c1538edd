#include "app/sim/hil.hpp"

#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <future>
#include <memory>
#include <stdexcept>
#include <thread>

#include "app/sim/can_drives.hpp"
#include "app/sim/child_process.hpp"
#include "app/sim/hil_frames.hpp"
#include "app/sim/hil_truth.hpp"
#include "app/sim/lidar_sim.hpp"
#include "app/sim/odometry_sim.hpp"
#include "app/sim/outcome.hpp"
#include "app/sim/raycast.hpp"
#include "app/sim/settings_yaml.hpp"
#include "app/sim/udp_packet_sink.hpp"
#include "app/sim/vehicle.hpp"

namespace ramp::sim {
namespace {

constexpr double kTracePeriod_s = 0.1;
constexpr double kGoalRepeat_s = 1.0;   // until the status shows the goal taken
constexpr int kStatusPollSteps = 10;    // rt/ramp/status is taken every 10 ms
constexpr double kFramePeriod_s = 0.5;  // the robot publishes its map at 2 Hz
constexpr double kProgressPeriod_s = 1.0;

double clock_s(clockid_t id) noexcept {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

void sleep_until(double mono_s) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(std::floor(mono_s));
  ts.tv_nsec = static_cast<long>((mono_s - std::floor(mono_s)) * 1e9);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
  }
}

RealTimeStats real_time_stats(std::vector<float>& late_ms, double sim_s, double wall_s) {
  RealTimeStats r;
  r.steps = late_ms.size();
  r.late_steps = static_cast<std::uint64_t>(
      std::count_if(late_ms.begin(), late_ms.end(), [](float v) { return v > 1.0f; }));
  for (std::size_t i = 0; i < late_ms.size(); ++i) {
    r.stalls += late_ms[i] > 10.0f && (i == 0 || late_ms[i - 1] <= 10.0f);
  }
  if (!late_ms.empty()) {
    std::sort(late_ms.begin(), late_ms.end());
    r.lateness_median_ms = late_ms[late_ms.size() / 2];
    r.lateness_p99_ms = late_ms[static_cast<std::size_t>(0.99 * (late_ms.size() - 1))];
    r.lateness_max_ms = late_ms.back();
  }
  r.sim_per_wall = wall_s > 0 ? sim_s / wall_s : 0.0;
  return r;
}

// The verdict whose name the robot's status gave as its goal rejection.
app::GoalVerdict goal_verdict_named(const std::string& name) noexcept {
  for (int v = 1; v < static_cast<int>(app::GoalVerdict::kCount); ++v) {
    const auto verdict = static_cast<app::GoalVerdict>(v);
    if (name == app::goal_verdict_name(verdict)) return verdict;
  }
  return app::GoalVerdict::kCount;  // a reason this build does not know
}

// The robot is ready for the goal: its status shows odometry accepted and a
// LiDAR slice, and it talks to the drives.
bool robot_ready(const RobotStatus& s, const CanDrives& drives) noexcept {
  return s.samples > 0 && s.odom_accepted > 0 && s.lidar_stamp_s > 0.0 &&
         drives.drives().frames_received() > 0;
}

// One line per simulated second; on a terminal the line is rewritten in place.
class ProgressLine {
 public:
  explicit ProgressLine(bool on) : on_(on), tty_(on && isatty(STDOUT_FILENO) == 1) {}
  ~ProgressLine() {
    if (tty_ && printed_) std::printf("\n");
  }
  void offer(double t_s, const VehicleState& st, const RobotStatus& robot) {
    if (!on_ || t_s + 1e-9 < next_s_) return;
    next_s_ += kProgressPeriod_s;
    printed_ = true;
    std::printf("%st %5.1f s  x %6.2f m  y %6.2f m  speed %4.2f m/s  robot: %s%s", tty_ ? "\r" : "",
                t_s, st.position_m.x(), st.position_m.y(), st.velocity_mps.norm(),
                robot.state.empty() ? "(no status yet)" : robot.state.c_str(),
                tty_ ? "\033[K" : "\n");
    std::fflush(stdout);
  }

 private:
  bool on_, tty_, printed_ = false;
  double next_s_ = 0.0;
};

}  // namespace

app::Settings hil_settings(const app::Settings& robot, const Scenario& s, std::uint64_t seed,
                           const std::string& out_dir) {
  app::Settings h = sil_settings(robot, s, seed);
  h.lidar.bind_address = "127.0.0.1";
  h.lidar.source = hal::LidarSourceKind::kUdp;
  h.lidar.data_port = free_udp_port();
  do {
    h.lidar.position_port = free_udp_port();
  } while (h.lidar.position_port == h.lidar.data_port);
  h.can.transport = hal::CanTransportKind::kSeqpacket;
  h.can.protocol = hal::CanProtocol::kCia402;
  // The drives stop on their own (0x6085, commissioned by ramp) at the
  // body's braking limit, as the drills assume.
  h.can.quick_stop_decel_mps2 = h.vehicle.brake_decel_mps2();
  h.can.socket_path = out_dir + "/can.sock";
  if (h.can.socket_path.size() > 100) {  // sun_path holds 108 bytes
    h.can.socket_path = "/tmp/ramp-hil-" + std::to_string(getpid()) + ".sock";
  }
  h.dds.enabled = true;
  // A domain per bench process: parallel benches and tests never meet.
  h.dds.domain_id = 200 + static_cast<int>(getpid() % 30);
  return h;
}

HilResult run_hil(const Scenario& scenario, const app::Settings& hil, std::uint64_t seed,
                  const std::string& pipeline_label, const std::string& base_dir,
                  const HilOptions& opt) {
  const World world = build_world(scenario, seed, base_dir);
  const RayCaster caster(world);
  auto vehicle = make_mujoco_vehicle(world, scenario, hil.vehicle.max_wheel_speed_mps);
  LidarSim lidar(scenario.lidar, caster, seed);
  OutcomeDetector outcome(scenario, world);
  OdometrySim odometry(scenario.odometry, seed);
  UdpPacketSink wire(static_cast<std::uint16_t>(hil.lidar.data_port));
  const bool record = !opt.frames_dir.empty();
  HilDds dds(hil, opt.cyclone_uri, record);
  std::unique_ptr<HilFrameRecorder> frames;
  if (record) frames = std::make_unique<HilFrameRecorder>(opt.frames_dir, kFramePeriod_s);
  RobotMap robot_map;
  RobotPlan robot_plan;
  RobotRollouts robot_rollouts;
  ProgressLine progress(opt.progress);

  // The robot gets these settings as a file, as on the robot; reading it
  // back must give them unchanged.
  const std::string config_path = opt.out_dir + "/ramp.yaml";
  std::ofstream(config_path) << settings_to_yaml(hil);
  if (app::describe_settings(app::load_settings_file(config_path)) != app::describe_settings(hil)) {
    throw std::runtime_error(config_path + " does not read back as the settings it was made of");
  }
  // The drives listen before the robot starts: `ramp run` connects once at
  // start-up.
  std::filesystem::remove(hil.can.socket_path);
  auto accepted = std::async(std::launch::async, hal::accept_seqpacket, hil.can.socket_path,
                             opt.ready_timeout_s);
  while (!std::filesystem::exists(hil.can.socket_path) &&
         accepted.wait_for(std::chrono::milliseconds(5)) != std::future_status::ready) {
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(20));  // bind() to listen()
  const double spawn_wall_s = clock_s(CLOCK_MONOTONIC);
  std::vector<std::string> argv = {opt.ramp_binary,     "run", "--config", config_path,
                                   "--status-period-s", "5"};
  argv.insert(argv.end(), opt.ramp_args.begin(), opt.ramp_args.end());
  std::unique_ptr<GroundTruthRecorder> truth;
  if (!opt.record_dir.empty()) {
    argv.insert(argv.end(), {"--record", opt.record_dir + "/ramp.mcap"});
    truth = std::make_unique<GroundTruthRecorder>(opt.record_dir + "/ground_truth.mcap",
                                                  hil.dds.odom_frame_id, world.obstacles);
  }
  ChildProcess ramp(argv, opt.out_dir + "/ramp.log");
  // A drive without torque lets its wheel slow at the platform's braking limit.
  CanDrives drives(hil.can, accepted.get(),  // throws when the robot never connected
                   hil.vehicle.brake_decel_mps2());

  HilResult out;
  TrialResult& result = out.trial;
  result.scenario = scenario.name;
  result.pipeline = pipeline_label;
  result.seed = seed;
  result.obstacles = world.obstacles;
  RobotStatus& robot = out.robot;

  const double dt = vehicle->step_s();
  const double mono0 = clock_s(CLOCK_MONOTONIC);
  std::vector<float> late_ms;
  late_ms.reserve(
      static_cast<std::size_t>((scenario.outcome.time_limit_s + opt.ready_timeout_s) / dt) + 16);
  bool odometry_stopped = false, end_trial = false, goal_published = false;
  Eigen::Vector3d odometry_offset_m = Eigen::Vector3d::Zero();
  double start_s = -1.0, next_goal_s = 0.0, next_trace_s = 0.0, start_wall_s = 0.0;
  VehicleState st = vehicle->state();
  TimedPose prev = sensor_pose(st.t_s, st.position_m, st.rotation, scenario.lidar);
  for (std::uint64_t k = 1;; ++k) {
    const double deadline_s = mono0 + static_cast<double>(k) * dt;
    sleep_until(deadline_s);
    late_ms.push_back(static_cast<float>((clock_s(CLOCK_MONOTONIC) - deadline_s) * 1e3));

    drives.step(clock_s(CLOCK_MONOTONIC) - mono0, dt, 0.5 * (st.wheel_mps[0] + st.wheel_mps[2]),
                0.5 * (st.wheel_mps[1] + st.wheel_mps[3]));
    vehicle->set_wheel_targets(drives.left_mps(), drives.right_mps());
    vehicle->step();
    st = vehicle->state();
    const TimedPose cur = sensor_pose(st.t_s, st.position_m, st.rotation, scenario.lidar);
    lidar.advance(prev, cur, wire);
    prev = cur;
    odometry.sample(st);
    // Stamped in the clock the robot's UDP receiver stamps the packets of
    // this step with: now, less the sample's age. When physics runs late the
    // two stay together (stamping the start's system time + t put odometry
    // the lateness behind the LiDAR: "lidar and odometry clocks disagree").
    const double sensor_now_s = clock_s(CLOCK_REALTIME);
    if (truth) truth->offer(sensor_now_s, st);
    odometry.deliver(st.t_s, [&](const app::OdomSample& o) {
      if (odometry_stopped) return;
      app::OdomSample published = o;
      published.pose.translation_m += odometry_offset_m;
      dds.publish_odometry(published, sensor_now_s - (st.t_s - o.stamp_s));
    });
    if (record && k % kStatusPollSteps == 0) {
      (void)dds.take_map(robot_map);
      (void)dds.take_plan(robot_plan);
      (void)dds.take_rollouts(robot_rollouts);
    }
    if (k % kStatusPollSteps == 0 && dds.take_status(robot)) {
      if (out.robot_states.empty() || out.robot_states.back().second != robot.state) {
        out.robot_states.emplace_back(start_s < 0 ? 0.0 : st.t_s - start_s, robot.state);
      }
    }
    (void)ramp.alive();

    if (start_s < 0.0) {  // the robot's start-up: it stands, the goal waits
      if (robot_ready(robot, drives)) {
        start_s = next_goal_s = st.t_s;
        start_wall_s = clock_s(CLOCK_MONOTONIC);
        out.ready = true;
        out.startup_s = start_wall_s - spawn_wall_s;
      } else if (clock_s(CLOCK_MONOTONIC) - spawn_wall_s > opt.ready_timeout_s ||
                 ramp.exit_status() >= 0) {
        break;
      } else {
        continue;
      }
    }
    // Only the bench publishes goals: a rejection in the status after ours
    // is the robot refusing the trial's goal (SIL applies the same checks).
    const bool refused = goal_published && !robot.goal_active && !robot.goal_rejection.empty();
    if (!robot.goal_active && !refused && st.t_s >= next_goal_s) {
      dds.publish_goal(scenario.goal.x_m, scenario.goal.y_m, clock_s(CLOCK_REALTIME));
      goal_published = true;
      next_goal_s += kGoalRepeat_s;
    }
    VehicleState trial_state = st;  // the outcome detector's clock is the trial's
    trial_state.t_s -= start_s;
    if (refused) result.goal_verdict = goal_verdict_named(robot.goal_rejection);
    const Outcome o = refused ? outcome.goal_refused(trial_state.t_s)
                              : outcome.update(trial_state, vehicle->contacts(),
                                               0.5 * (drives.left_mps() + drives.right_mps()));
    if (trial_state.t_s + 1e-9 >= next_trace_s || o != Outcome::kRunning) {
      next_trace_s += kTracePeriod_s;
      // The map lives in the robot's process (known: false); its status comes over DDS.
      result.trace.push_back({.t_s = trial_state.t_s,
                              .x_m = st.position_m.x(),
                              .y_m = st.position_m.y(),
                              .speed_mps = st.velocity_mps.norm(),
                              .yaw_deg = body_yaw_deg(st),
                              .known = false,
                              .state = robot.state_code >= 0
                                           ? static_cast<app::DriveState>(robot.state_code)
                                           : app::DriveState::kNoGoal,
                              .feasible_samples = -1});
    }
    if (frames) (void)frames->offer(trial_state.t_s, st, robot_map, robot_plan, robot_rollouts);
    progress.offer(trial_state.t_s, st, robot);
    if (opt.drill) {
      HilStep step{trial_state.t_s,  late_ms.back(),    st,       ramp, wire, drives,
                   odometry_stopped, odometry_offset_m, end_trial};
      opt.drill(step);
    }
    if (o != Outcome::kRunning || end_trial) break;
  }
  const double end_wall_s = clock_s(CLOCK_MONOTONIC);
  out.ramp_exit = ramp.stop(10.0);
  if (truth) truth->close();

  result.report = outcome.report();
  summarise_trace(result);
  result.stand_reason = stand_reason(result, scenario.outcome.stuck_window_s);
  // The map lives in the robot's process: known / unknown speeds are not
  // observed here.
  result.avg_known_mps = result.avg_unknown_mps = NAN;
  result.plan_ms_median = robot.plan_ms_median;
  result.plan_ms_max = robot.plan_ms_max;
  result.map_ms_median = robot.map_ms_median;
  result.map_ms_max = robot.map_ms_max;
  result.wall_s = out.ready ? end_wall_s - start_wall_s : 0.0;
  out.real_time = real_time_stats(late_ms, st.t_s, end_wall_s - mono0);
  out.packets_sent = wire.sent();
  out.packets_failed = wire.failed();
  out.odometry_published = dds.odometry_published();
  out.can_frames_received = drives.drives().frames_received();
  out.drive_watchdog_stops = drives.drives().watchdog_stops();
  for (int w = 0; w < 2; ++w) {
    out.master_loss_reactions += drives.drives().drive(w).master_loss_reactions;
  }
  return out;
}

}  // namespace ramp::sim
