#include "app/sim/sil.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <numbers>

#include "app/runtime/control_task.hpp"
#include "app/runtime/input_checks.hpp"
#include "app/runtime/lidar_input.hpp"
#include "app/runtime/mapper_task.hpp"
#include "app/runtime/pose_provider.hpp"
#include "app/runtime/wiring.hpp"
#include "app/sim/lidar_sim.hpp"
#include "app/sim/odometry_sim.hpp"
#include "app/sim/raycast.hpp"
#include "app/sim/sim_packet_source.hpp"
#include "app/sim/sim_wheels.hpp"
#include "app/sim/vehicle.hpp"
#include "ramp/core/plan/planner.hpp"
#include "ramp/hal/lidar/lidar_driver.hpp"
#include "ramp/hal/lidar/velodyne_calibration.hpp"

namespace ramp::sim {
namespace {

constexpr double kTracePeriod_s = 0.1;

std::int64_t to_ns(double t_s) { return static_cast<std::int64_t>(std::llround(t_s * 1e9)); }

bool known_at(const core::TerrainMap& m, double x_m, double y_m) {
  if (m.width == 0) return false;
  const int c = static_cast<int>(std::floor((x_m - m.origin_x_m) / m.resolution_m));
  const int r = static_cast<int>(std::floor((y_m - m.origin_y_m) / m.resolution_m));
  return m.contains(c, r) && m.state[m.index(c, r)] == core::CellState::kFree;
}

std::array<int, core::kViolationKinds> violated_of(const app::ControlStatus& cs) {
  std::array<int, core::kViolationKinds> out{};
  for (int b = 0; b < core::kViolationKinds; ++b) {
    out[b] = cs.violated_samples[b].load(std::memory_order_relaxed);
  }
  return out;
}

// The known ground under a robot at its start reaches the lowest beam's ring
// on level ground (plus half a cell), as the robot configs set it for their
// own mount (config/sim.yaml: 0.85 m up, -15 deg, 3.3 m): a trial that moves
// the sensor moves the ring, and a robot whose start disc ended short of it
// drove into a ring of ground no beam had seen, stood on an unknown cell and
// crept (a Husky with the sensor 1 m up). Never less than the config's.
double start_ground_radius_m(const app::Settings& robot) {
  if (robot.map.start_ground_radius_m <= 0.0) return 0.0;  // off stays off
  const hal::VelodyneCalibration table = hal::builtin_calibration(robot.lidar.model);
  double lowest_rad = 0.0;
  for (const auto& l : table.lasers) lowest_rad = std::min(lowest_rad, l.vert_correction_rad);
  const double ring_m = lowest_rad < 0.0 ? robot.lidar.extrinsics.z_m / std::tan(-lowest_rad) : 0.0;
  return std::max(robot.map.start_ground_radius_m, ring_m + 0.5 * robot.map.resolution_m);
}

// One row of the trace: where the body is and what the control cycle says.
TracePoint trace_point(const VehicleState& st, const app::ControlTask& control) {
  const auto& cs = control.status();
  return {.t_s = st.t_s,
          .x_m = st.position_m.x(),
          .y_m = st.position_m.y(),
          .speed_mps = st.velocity_mps.norm(),
          .yaw_deg = body_yaw_deg(st),
          .known = known_at(control.map_in_use(), st.position_m.x(), st.position_m.y()),
          .state = cs.state.load(std::memory_order_relaxed),
          .feasible_samples = cs.feasible_samples.load(std::memory_order_relaxed),
          .violated_samples = violated_of(cs)};
}

// The plan and map update times of the trial (wall clock, not part of its outcome).
void record_stage_times(TrialResult& r, const app::ControlTask& control,
                        const app::MapperTask& mapper) {
  const auto ms = [](std::int64_t ns) { return static_cast<double>(ns) / 1e6; };
  const auto& plan = control.status().plan.ns;
  const auto& update = mapper.counters().update.ns;
  r.plan_ms_median = ms(plan.percentile_ns(0.5));
  r.plan_ms_max = ms(plan.max_ns());
  r.map_ms_median = ms(update.percentile_ns(0.5));
  r.map_ms_max = ms(update.max_ns());
}

}  // namespace

double body_yaw_deg(const VehicleState& st) {
  const Eigen::Vector3d fwd = st.rotation * Eigen::Vector3d::UnitX();
  return std::atan2(fwd.y(), fwd.x()) * 180.0 / std::numbers::pi;
}

std::string stand_reason(const TrialResult& r, double window_s) {
  if (r.report.outcome == Outcome::kGoal || r.trace.empty()) return "";
  const double from_s = r.trace.back().t_s - window_s;
  std::map<app::DriveState, int> states;
  long feasible = 0, planned = 0;
  std::array<long, core::kViolationKinds> broke{};
  for (const auto& p : r.trace) {
    if (p.t_s < from_s) continue;
    ++states[p.state];
    if (p.state != app::DriveState::kDriving && p.state != app::DriveState::kPlanInfeasible)
      continue;
    if (p.feasible_samples < 0) continue;  // HIL: the status only
    ++planned;
    feasible += p.feasible_samples;
    for (int b = 0; b < core::kViolationKinds; ++b) broke[b] += p.violated_samples[b];
  }
  const auto top = std::max_element(states.begin(), states.end(), [](const auto& a, const auto& b) {
    return a.second < b.second;
  });
  std::string out = app::drive_state_name(top->first);
  if (planned > 0) {
    const int worst =
        static_cast<int>(std::max_element(broke.begin(), broke.end()) - broke.begin());
    char b[160];
    std::snprintf(b, sizeof b, " (mean %ld feasible samples; most broke %s, %ld a plan)",
                  feasible / planned, core::kViolationNames[worst], broke[worst] / planned);
    out += b;
  }
  return out;
}

void summarise_trace(TrialResult& r) {
  double sum = 0, known = 0, unknown = 0;
  int n_known = 0, n_unknown = 0;
  for (const auto& p : r.trace) {
    sum += p.speed_mps;
    r.max_speed_mps = std::max(r.max_speed_mps, p.speed_mps);
    (p.known ? known : unknown) += p.speed_mps;
    ++(p.known ? n_known : n_unknown);
  }
  const auto n = static_cast<double>(r.trace.size());
  r.avg_speed_mps = r.trace.empty() ? 0.0 : sum / n;
  r.avg_known_mps = n_known > 0 ? known / n_known : NAN;
  r.avg_unknown_mps = n_unknown > 0 ? unknown / n_unknown : NAN;
}

app::Settings sil_settings(const app::Settings& robot, const Scenario& s, std::uint64_t seed) {
  app::Settings out = robot;
  out.lidar.model =
      s.lidar.model == SimLidarModel::kVlp32c ? hal::LidarModel::kVlp32c : hal::LidarModel::kVlp16;
  out.lidar.calibration_file.clear();  // the nominal table, which the simulator fires
  out.lidar.allowed_sources = {"127.0.0.1"};
  out.lidar.extrinsics = {s.lidar.x_m,      s.lidar.y_m,       s.lidar.z_m,
                          s.lidar.roll_deg, s.lidar.pitch_deg, s.lidar.yaw_deg};
  out.planner.seed = seed;
  out.map.start_ground_radius_m = start_ground_radius_m(out);
  return out;
}

TrialResult run_trial(const Scenario& scenario, const app::Settings& robot, std::uint64_t seed,
                      const std::string& pipeline_label, const std::string& base_dir,
                      const MapProbe& probe) {
  const auto wall0 = std::chrono::steady_clock::now();
  const app::Settings settings = sil_settings(robot, scenario, seed);
  const World world = build_world(scenario, seed, base_dir);
  const RayCaster caster(world);
  auto vehicle = make_mujoco_vehicle(world, scenario, settings.vehicle.max_wheel_speed_mps);
  LidarSim lidar(scenario.lidar, caster, seed);
  OutcomeDetector outcome(scenario, world);
  OdometrySim odometry(scenario.odometry, seed);

  // The robot's side: the graph app::Stack runs, stepped here without threads
  // (and the LiDAR watchdog's clock is the simulated one: kept here).
  std::atomic<bool> drained{false};
  auto source = std::make_unique<SimPacketSource>(
      static_cast<std::uint16_t>(settings.lidar.data_port), drained);
  SimPacketSource& wire = *source;
  SimWheels wheels(settings.can.max_wheel_mps);
  app::Wiring robot_side = app::build_wiring(
      settings, app::WiringOptions{.lidar_driver = std::make_unique<hal::LidarDriver>(
                                       settings.lidar, std::move(source)),
                                   .wheels = &wheels});
  app::LidarInput& lidar_input = *robot_side.lidar;
  app::MapperTask& mapper = *robot_side.mapper;
  app::ControlTask& control = *robot_side.control;
  app::InputEnds& inputs = robot_side.inputs;

  TrialResult result;
  result.scenario = scenario.name;
  result.pipeline = pipeline_label;
  result.seed = seed;
  result.obstacles = world.obstacles;
  // The goal is handed over under the robot's own goal checks, as its DDS
  // goal input would judge it (HIL): a refused goal is the trial's outcome.
  VehicleState st = vehicle->state();
  const app::GoalRules rules = app::goal_rules(settings.dds, settings.map.size_m);
  const app::GoalVerdict verdict =
      app::check_goal({rules.frame_id, scenario.goal.x_m, scenario.goal.y_m}, rules,
                      st.position_m.x(), st.position_m.y());
  result.goal_verdict = verdict;
  if (verdict != app::GoalVerdict::kAccepted) {
    (void)outcome.goal_refused(st.t_s);
    result.trace.push_back({.t_s = st.t_s,
                            .x_m = st.position_m.x(),
                            .y_m = st.position_m.y(),
                            .yaw_deg = body_yaw_deg(st),
                            .state = app::DriveState::kNoGoal});
    result.report = outcome.report();
    summarise_trace(result);
    result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    return result;
  }
  inputs.goal.back() = {scenario.goal.x_m, scenario.goal.y_m, true};
  inputs.goal.publish();
  const auto period_ns = static_cast<std::int64_t>(std::llround(1e9 / settings.planner.rate_hz));
  std::int64_t next_cycle_ns = period_ns;
  std::uint64_t cycle = 0;
  double next_trace_s = 0.0;
  TimedPose prev = sensor_pose(st.t_s, st.position_m, st.rotation, scenario.lidar);
  while (true) {
    vehicle->set_wheel_targets(wheels.left_mps(), wheels.right_mps());
    vehicle->step();
    st = vehicle->state();
    const std::int64_t now_ns = to_ns(st.t_s);
    const TimedPose cur = sensor_pose(st.t_s, st.position_m, st.rotation, scenario.lidar);
    lidar.advance(prev, cur, wire);
    prev = cur;
    odometry.sample(st);
    odometry.deliver(st.t_s, [&](app::OdomSample o) {
      o.received_ns = now_ns;  // the watchdog's clock is the simulated one
      (void)inputs.poses.push(o);
    });
    // The LiDAR input drains the wire through the robot's driver, then the
    // mapper takes every finished slice: in lockstep, as fast as needed.
    const std::uint64_t slices = lidar_input.counters().slices.load();
    drained = false;
    lidar_input.run(drained);
    (void)mapper.drain();
    if (lidar_input.counters().slices.load() != slices) robot_side.scan_clock.store(now_ns);
    if (now_ns >= next_cycle_ns) {
      control.on_cycle({cycle++, next_cycle_ns, now_ns, period_ns});
      next_cycle_ns += period_ns;
    }
    const Outcome o =
        outcome.update(st, vehicle->contacts(), 0.5 * (wheels.left_mps() + wheels.right_mps()));
    if (st.t_s + 1e-9 >= next_trace_s || o != Outcome::kRunning) {
      next_trace_s += kTracePeriod_s;
      result.trace.push_back(trace_point(st, control));
      if (probe && !probe(st, control.map_in_use())) break;
    }
    if (o != Outcome::kRunning) break;
  }
  result.report = outcome.report();
  summarise_trace(result);
  result.stand_reason = stand_reason(result, scenario.outcome.stuck_window_s);
  record_stage_times(result, control, mapper);
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return result;
}

}  // namespace ramp::sim
