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
#include "app/sim/hil_realtime.hpp"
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

app::Settings hil_target_settings(const app::Settings& robot, const Scenario& s, std::uint64_t seed,
                                  const std::string& out_dir, const HilTarget& target) {
  app::Settings h = hil_settings(robot, s, seed, out_dir);
  if (!target.remote()) return h;
  if (target.lidar_port <= 0 || target.lidar_port >= 65535) {
    throw std::invalid_argument("hil --target-lidar: port " + std::to_string(target.lidar_port) +
                                ": allowed: 1..65534 (position packets go to port + 1)");
  }
  h.lidar.bind_address = "0.0.0.0";
  h.lidar.data_port = target.lidar_port;
  h.lidar.position_port = target.lidar_port + 1;
  const UdpPacketSink probe(static_cast<std::uint16_t>(target.lidar_port), target.lidar_address);
  h.lidar.allowed_sources = {probe.source_address()};
  if (!target.can_interface.empty()) {
    h.can.transport = hal::CanTransportKind::kSocketCan;
    h.can.interface = target.can_interface;
  } else if (!target.can_socket.empty()) {
    h.can.socket_path = target.can_socket;
  }
  h.dds.domain_id = robot.dds.domain_id;  // both computers must agree on it
  return h;
}

namespace {

// Everything a trial runs on, made before the robot starts.
struct Bench {
  Bench(const Scenario& sc, const app::Settings& hil, std::uint64_t seed,
        const std::string& base_dir, const HilOptions& opt)
      : scenario(sc),
        world(build_world(sc, seed, base_dir)),
        caster(world),
        vehicle(make_mujoco_vehicle(world, sc, hil.vehicle.max_wheel_speed_mps)),
        lidar(sc.lidar, caster, seed),
        outcome(sc, world),
        odometry(sc.odometry, seed),
        wire(static_cast<std::uint16_t>(hil.lidar.data_port),
             opt.target.remote() ? opt.target.lidar_address : "127.0.0.1"),
        record(!opt.frames_dir.empty()),
        dds(hil, opt.cyclone_uri, record),
        progress(opt.progress) {
    if (record) frames = std::make_unique<HilFrameRecorder>(opt.frames_dir, kFramePeriod_s);
    if (!opt.record_dir.empty()) {
      truth = std::make_unique<GroundTruthRecorder>(opt.record_dir + "/ground_truth.mcap",
                                                    hil.dds.odom_frame_id, world.obstacles);
    }
  }
  const Scenario& scenario;
  const World world;
  const RayCaster caster;
  std::unique_ptr<VehicleSim> vehicle;
  LidarSim lidar;
  OutcomeDetector outcome;
  OdometrySim odometry;
  UdpPacketSink wire;
  const bool record;
  HilDds dds;
  std::unique_ptr<HilFrameRecorder> frames;
  std::unique_ptr<GroundTruthRecorder> truth;
  RobotMap robot_map;
  RobotPlan robot_plan;
  RobotRollouts robot_rollouts;
  ProgressLine progress;
};

// The robot's side: its process (none for a remote target) and the drives
// it talks to.
struct Robot {
  std::unique_ptr<ChildProcess> process;
  std::unique_ptr<CanDrives> drives;
  double spawn_wall_s = 0.0;
};

// What the physics loop hands to collect and judge.
struct LoopEnd {
  std::vector<float> late_ms;
  double start_wall_s = 0.0, end_wall_s = 0.0, mono0_s = 0.0, paused_s = 0.0, sim_s = 0.0;
};

// The settings file the robot runs, written and read back.
// It appears whole (renamed into place): a remote robot may start on it at once.
void write_robot_config(const app::Settings& hil, const std::string& path) {
  const std::string part = path + ".part";
  std::ofstream(part) << settings_to_yaml(hil);
  if (app::describe_settings(app::load_settings_file(part)) != app::describe_settings(hil)) {
    throw std::runtime_error(path + " does not read back as the settings it was made of");
  }
  std::filesystem::rename(part, path);
}

// The drives' link: SocketCAN opens at once; on the seqpacket transport the
// drives listen before the robot starts (`ramp run` connects once at
// start-up), and accept on a thread.
std::future<std::unique_ptr<hal::FdCanTransport>> open_drive_link(const app::Settings& hil,
                                                                  double timeout_s) {
  if (hil.can.transport == hal::CanTransportKind::kSocketCan) {
    std::promise<std::unique_ptr<hal::FdCanTransport>> now;
    now.set_value(hal::open_socketcan(hil.can.interface));
    return now.get_future();
  }
  std::filesystem::remove(hil.can.socket_path);
  auto accepted =
      std::async(std::launch::async, hal::accept_seqpacket, hil.can.socket_path, timeout_s);
  while (!std::filesystem::exists(hil.can.socket_path) &&
         accepted.wait_for(std::chrono::milliseconds(5)) != std::future_status::ready) {
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(20));  // bind() to listen()
  return accepted;
}

// Stage 2, start ramp: the drives listen, the config file is written, and
// ramp is spawned with it, or (a remote target) started from the same file
// by whoever runs that computer.
Robot start_ramp(const app::Settings& hil, const HilOptions& opt) {
  Robot r;
  auto link = open_drive_link(hil, opt.ready_timeout_s);
  const std::string config_path = opt.out_dir + "/ramp.yaml";
  write_robot_config(hil, config_path);
  r.spawn_wall_s = clock_s(CLOCK_MONOTONIC);
  if (!opt.target.remote()) {
    std::vector<std::string> argv = {opt.ramp_binary,     "run", "--config", config_path,
                                     "--status-period-s", "5"};
    argv.insert(argv.end(), opt.ramp_args.begin(), opt.ramp_args.end());
    if (!opt.record_dir.empty())
      argv.insert(argv.end(), {"--record", opt.record_dir + "/ramp.mcap"});
    r.process = std::make_unique<ChildProcess>(argv, opt.out_dir + "/ramp.log",
                                               ramp_cpus_beside(opt.physics.cpu));
  }
  // A drive without torque lets its wheel slow at the platform's braking limit.
  r.drives = std::make_unique<CanDrives>(hil.can, link.get(),  // throws: never connected
                                         hil.vehicle.brake_decel_mps2());
  return r;
}

// Whether the (possibly remote) robot has exited.
bool robot_exited(Robot& r) noexcept { return r.process && !r.process->alive(); }

// What a fault drill has broken of the robot's inputs.
struct Breaks {
  bool odometry_stopped = false, end_trial = false;
  Eigen::Vector3d odometry_offset_m = Eigen::Vector3d::Zero();
};

// One step of the world: the drives handle the robot's frames, physics steps
// at their speeds, the LiDAR fires into the wire, odometry goes out.
void step_world(Bench& b, CanDrives& drives, const PhysicsPacer& pacer, const Breaks& breaks,
                VehicleState& st, TimedPose& prev) {
  drives.step(clock_s(CLOCK_MONOTONIC) - pacer.start_mono_s(), b.vehicle->step_s(),
              0.5 * (st.wheel_mps[0] + st.wheel_mps[2]), 0.5 * (st.wheel_mps[1] + st.wheel_mps[3]));
  b.vehicle->set_wheel_targets(drives.left_mps(), drives.right_mps());
  b.vehicle->step();
  st = b.vehicle->state();
  const TimedPose cur = sensor_pose(st.t_s, st.position_m, st.rotation, b.scenario.lidar);
  b.lidar.advance(prev, cur, b.wire);
  prev = cur;
  b.odometry.sample(st);
  // Simulated time on the sensor clock (PhysicsPacer::sensor_stamp_s):
  // intervals never shorter than the simulated ones, so no false jump.
  if (b.truth) b.truth->offer(pacer.sensor_stamp_s(st.t_s), st);
  b.odometry.deliver(st.t_s, [&](const app::OdomSample& o) {
    if (breaks.odometry_stopped) return;
    app::OdomSample published = o;
    published.pose.translation_m += breaks.odometry_offset_m;
    b.dds.publish_odometry(published, pacer.sensor_stamp_s(o.stamp_s));
  });
}

// Every kStatusPollSteps: the robot's outputs over DDS, each new state of
// its status at trial time t_s.
void poll_robot(Bench& b, std::uint64_t k, double t_s, HilResult& out) {
  if (k % kStatusPollSteps != 0) return;
  if (b.record) {
    (void)b.dds.take_map(b.robot_map);
    (void)b.dds.take_plan(b.robot_plan);
    (void)b.dds.take_rollouts(b.robot_rollouts);
  }
  if (b.dds.take_status(out.robot) &&
      (out.robot_states.empty() || out.robot_states.back().second != out.robot.state)) {
    out.robot_states.emplace_back(t_s, out.robot.state);
  }
}

// The map lives in the robot's process (known: false); its status comes over DDS.
TracePoint trace_point(double t_s, const VehicleState& st, const RobotStatus& status) {
  return {.t_s = t_s,
          .x_m = st.position_m.x(),
          .y_m = st.position_m.y(),
          .speed_mps = st.velocity_mps.norm(),
          .yaw_deg = body_yaw_deg(st),
          .known = false,
          .state = status.state_code >= 0 ? static_cast<app::DriveState>(status.state_code)
                                          : app::DriveState::kNoGoal,
          .feasible_samples = -1};
}

// Stage 3, the physics loop: 1 ms steps paced to the wall clock until an
// outcome, a drill's end or a robot that never came up.
LoopEnd run_physics_loop(Bench& b, Robot& robot, const HilOptions& opt, HilResult& out) {
  TrialResult& result = out.trial;
  RobotStatus& status = out.robot;
  const Scenario& scenario = b.scenario;
  const double dt = b.vehicle->step_s();
  LoopEnd end;  // the trial's figures
  end.late_ms.reserve(
      static_cast<std::size_t>((scenario.outcome.time_limit_s + opt.ready_timeout_s) / dt) + 16);
  const ScopedPhysicsPlacement placement(opt.physics);
  out.physics_thread = placement.note();
  PhysicsPacer pacer(dt, opt.max_catch_up_s);
  end.mono0_s = pacer.start_mono_s();
  CanDrives& drives = *robot.drives;
  Breaks breaks;
  bool goal_published = false;
  double start_s = -1.0, next_goal_s = 0.0, next_trace_s = 0.0;
  VehicleState st = b.vehicle->state();
  TimedPose prev = sensor_pose(st.t_s, st.position_m, st.rotation, scenario.lidar);
  for (std::uint64_t k = 1;; ++k) {
    end.late_ms.push_back(pacer.wait_next());
    step_world(b, drives, pacer, breaks, st, prev);
    poll_robot(b, k, start_s < 0 ? 0.0 : st.t_s - start_s, out);
    const bool exited = robot_exited(robot);

    if (start_s < 0.0) {  // the robot's start-up: it stands, the goal waits
      if (robot_ready(status, drives)) {
        start_s = next_goal_s = st.t_s;
        end.start_wall_s = clock_s(CLOCK_MONOTONIC);
        out.ready = true;
        out.startup_s = end.start_wall_s - robot.spawn_wall_s;
      } else if (clock_s(CLOCK_MONOTONIC) - robot.spawn_wall_s > opt.ready_timeout_s || exited) {
        break;
      } else {
        continue;
      }
    }
    // Only the bench publishes goals: a rejection in the status after ours
    // is the robot refusing the trial's goal (SIL applies the same checks).
    const bool refused = goal_published && !status.goal_active && !status.goal_rejection.empty();
    if (!status.goal_active && !refused && st.t_s >= next_goal_s) {
      b.dds.publish_goal(scenario.goal.x_m, scenario.goal.y_m, clock_s(CLOCK_REALTIME));
      goal_published = true;
      next_goal_s += kGoalRepeat_s;
    }
    VehicleState trial_state = st;  // the outcome detector's clock is the trial's
    trial_state.t_s -= start_s;
    if (refused) result.goal_verdict = goal_verdict_named(status.goal_rejection);
    const Outcome o = refused ? b.outcome.goal_refused(trial_state.t_s)
                              : b.outcome.update(trial_state, b.vehicle->contacts(),
                                                 0.5 * (drives.left_mps() + drives.right_mps()));
    if (trial_state.t_s + 1e-9 >= next_trace_s || o != Outcome::kRunning) {
      next_trace_s += kTracePeriod_s;
      result.trace.push_back(trace_point(trial_state.t_s, st, status));
    }
    if (b.frames) {
      (void)b.frames->offer(trial_state.t_s, st, b.robot_map, b.robot_plan, b.robot_rollouts);
    }
    b.progress.offer(trial_state.t_s, st, status);
    if (opt.drill) {
      HilStep step{trial_state.t_s,
                   end.late_ms.back(),
                   st,
                   *robot.process,
                   b.wire,
                   drives,
                   breaks.odometry_stopped,
                   breaks.odometry_offset_m,
                   breaks.end_trial};
      opt.drill(step);
    }
    if (o != Outcome::kRunning || breaks.end_trial) break;
  }
  end.end_wall_s = clock_s(CLOCK_MONOTONIC);
  end.paused_s = pacer.paused_s();
  end.sim_s = st.t_s;
  return end;
}

// Stage 4, collect: the trial result and the wires' counters.
void collect(Bench& b, Robot& robot, LoopEnd& end, HilResult& out) {
  out.ramp_exit = robot.process ? robot.process->stop(10.0) : -1;
  if (b.truth) b.truth->close();
  TrialResult& result = out.trial;
  result.report = b.outcome.report();
  summarise_trace(result);
  result.stand_reason = stand_reason(result, b.scenario.outcome.stuck_window_s);
  // The map lives in the robot's process: known / unknown speeds are not
  // observed here.
  result.avg_known_mps = result.avg_unknown_mps = NAN;
  result.plan_ms_median = out.robot.plan_ms_median;
  result.plan_ms_max = out.robot.plan_ms_max;
  result.map_ms_median = out.robot.map_ms_median;
  result.map_ms_max = out.robot.map_ms_max;
  result.wall_s = out.ready ? end.end_wall_s - end.start_wall_s : 0.0;
  out.real_time =
      real_time_stats(end.late_ms, end.sim_s, end.end_wall_s - end.mono0_s, end.paused_s);
  out.packets_sent = b.wire.sent();
  out.packets_failed = b.wire.failed();
  out.odometry_published = b.dds.odometry_published();
  const auto& drives = robot.drives->drives();
  out.can_frames_received = drives.frames_received();
  out.drive_watchdog_stops = drives.watchdog_stops();
  for (int w = 0; w < 2; ++w) out.master_loss_reactions += drives.drive(w).master_loss_reactions;
}

}  // namespace

// Stage 5, judge: a trial whose physics fell behind past the limits is the
// bench's (`invalid`), whatever the robot did; what it did stays in the reason.
void judge_real_time(const RealTimeLimits& limits, HilResult& out) {
  const std::string late = real_time_verdict(out.real_time, limits);
  if (late.empty()) return;
  OutcomeReport& r = out.trial.report;
  out.trial.stand_reason = late + " (the robot's trial: " +
                           std::string(kOutcomeNames[static_cast<std::size_t>(r.outcome)].first) +
                           ")";
  r.outcome = Outcome::kInvalid;
}

HilResult run_hil(const Scenario& scenario, const app::Settings& hil, std::uint64_t seed,
                  const std::string& pipeline_label, const std::string& base_dir,
                  const HilOptions& options) {
  if (options.drill && options.target.remote()) {
    throw std::invalid_argument("hil: fault drills need the ramp the bench starts, not a target");
  }
  HilOptions opt = options;
  opt.physics = physics_placement_above(opt.physics, hil.runtime);
  Bench bench(scenario, hil, seed, base_dir, opt);  // stage 1, set up
  Robot robot = start_ramp(hil, opt);
  HilResult out;
  out.trial.scenario = scenario.name;
  out.trial.pipeline = pipeline_label;
  out.trial.seed = seed;
  out.trial.obstacles = bench.world.obstacles;
  LoopEnd end = run_physics_loop(bench, robot, opt, out);
  collect(bench, robot, end, out);
  if (out.ready) judge_real_time(opt.limits, out);
  return out;
}

}  // namespace ramp::sim
