#include "app/runtime/control_task.hpp"

#include <algorithm>
#include <cmath>

#include "app/runtime/pose_provider.hpp"
#include "ramp/rt/monotonic_clock.hpp"

namespace ramp::app {

void WheelReport::publish(const hal::WheelFeedback& fb, hal::WheelPhase p) noexcept {
  phase.store(p, std::memory_order_relaxed);
  faulted_drive.store(fb.faulted_drive, std::memory_order_relaxed);
  const int d = fb.faulted_drive == 1 ? 1 : 0;
  error_code.store(fb.drives[d].error_code, std::memory_order_relaxed);
  drive_state.store(fb.drives[d].state, std::memory_order_relaxed);
  heartbeat_fresh.store(fb.drives[d].heartbeat_fresh, std::memory_order_relaxed);
  velocity_fresh.store(fb.velocity_fresh(), std::memory_order_relaxed);
  measured_left_mps.store(fb.left_mps(), std::memory_order_relaxed);
  measured_right_mps.store(fb.right_mps(), std::memory_order_relaxed);
}

hal::WheelFeedback WheelReport::feedback() const noexcept {
  hal::WheelFeedback fb;
  fb.phase = phase.load(std::memory_order_relaxed);
  fb.faulted_drive = faulted_drive.load(std::memory_order_relaxed);
  const int d = fb.faulted_drive == 1 ? 1 : 0;
  fb.drives[d].error_code = error_code.load(std::memory_order_relaxed);
  fb.drives[d].state = drive_state.load(std::memory_order_relaxed);
  fb.drives[d].heartbeat_fresh = heartbeat_fresh.load(std::memory_order_relaxed);
  fb.drives[0].velocity_mps = measured_left_mps.load(std::memory_order_relaxed);
  fb.drives[1].velocity_mps = measured_right_mps.load(std::memory_order_relaxed);
  return fb;
}

ControlTask::ControlTask(const Settings& settings, ControlPorts ports, core::Planner& planner,
                         hal::WheelCommandSink* wheels)
    : limits_{.judge = JudgeLimits::from(settings),
              .period_s = 1.0 / settings.planner.rate_hz,
              .stop_decel_mps2 = settings.watchdog.stop_decel_mps2,
              .infeasible_stop_decel_mps2 = settings.vehicle.brake_decel_mps2(),
              .goal_timeout_s = settings.watchdog.goal_timeout_s},
      rollouts_{.period_ns = ports.rollouts.connected() && settings.dds.rollouts_rate_hz > 0.0
                                 ? static_cast<std::int64_t>(1e9 / settings.dds.rollouts_rate_hz)
                                 : 0,
                .count = std::min(settings.dds.rollouts_count, planner.samples()),
                .step_stride = settings.dds.rollouts_step_stride},
      ports_(std::move(ports)),
      thread_{.name = "ramp-plan",
              .cpu = settings.runtime.planner_cpu,
              .fifo_priority = settings.runtime.planner_priority},
      period_ns_(static_cast<std::int64_t>(1e9 / settings.planner.rate_hz)),
      planner_(planner),
      wheels_{.sink = wheels, .faults = DriveFaultMonitor(DriveFaultParams::from(settings))},
      odom_jump_({.margin_m = settings.watchdog.odom_jump_m,
                  .resume_s = settings.watchdog.odom_jump_resume_s,
                  .max_speed_mps = settings.vehicle.max_wheel_speed_mps,
                  .max_accel_mps2 = settings.vehicle.max_wheel_accel_mps2}) {
  if (rollouts_.period_ns == 0) return;
  const auto n = static_cast<std::size_t>(rollouts_.count) *
                 static_cast<std::size_t>(planner.rollout_points(rollouts_.step_stride));
  ports_.rollouts.init([n](RolloutSnapshot& r) { r.points.resize(n); });
}

void ControlTask::on_cycle(const rt::CycleInfo& info) noexcept {
  const DriveState wheels = read_wheels(info.wake_ns);
  const CycleInputs in = take_inputs(info.wake_ns, wheels);
  DriveState state = judge(in, limits_.judge, info.wake_ns);
  const bool planned = state == DriveState::kDriving;
  WheelSpeeds cmd = decide(state);  // a plan may still end in a stop (infeasible, bad input)
  count_state(state);
  write_wheels(cmd, planned && state == DriveState::kDriving);
  hand_off(info, state, cmd, planned);
}

// The wheel port: activated on the first cycle, then read every cycle. What
// the driver returned (its WheelIo, phase and faults) becomes the wheel
// side's drive state; re-arm requests clear latched faults first, so a cause
// still present latches again in the same cycle.
DriveState ControlTask::read_wheels(std::int64_t now_ns) noexcept {
  WheelSide& w = wheels_;
  if (w.sink == nullptr) return DriveState::kDriving;
  const double now_s = static_cast<double>(now_ns) * 1e-9;
  if (!w.activated) {
    w.sink->activate(now_s);
    w.activated = true;
  }
  const hal::WheelIo io = w.sink->read(now_s, w.fb);
  if (io != hal::WheelIo::kOk) ++status_.wheel_io_errors;
  const hal::WheelPhase phase = w.sink->wheel_phase();
  if (phase == hal::WheelPhase::kOperational) w.up_once = true;
  status_.wheels.publish(w.fb, phase);
  const std::uint64_t arms = ports_.arm != nullptr ? ports_.arm->count() : 0;
  if (arms > w.arms_taken) {
    w.arms_taken = arms;
    w.faults.rearm();
    ++status_.rearms;
  }
  const DriveFaultVerdict v = w.faults.observe(w.fb, phase, last_cmd_, now_ns);
  for (std::size_t i = 0; i < kDriveFaultKinds; ++i) {
    if ((v.onsets >> i) & 1u) ++status_.drive_fault_episodes[i];
  }
  status_.fault_latched.set(w.faults.latched() ? 1 : 0);
  return wheel_drive_state(io, phase, w.up_once, v.stop);
}

// Takes the newest pose, goal and map (each channel read once) and offers
// the pose to the jump recovery; returns them as plain values for judge().
CycleInputs ControlTask::take_inputs(std::int64_t now_ns, DriveState wheels) noexcept {
  Taken& t = taken_;
  // The pose history rejected non-finite and backwards samples at the input;
  // here only the newest one matters.
  switch (ports_.poses.latest(t.pose)) {
    case ReadStatus::kOk:
      t.have_pose = true;
      break;
    case ReadStatus::kContended:  // keep the previous sample; staleness still applies
      ++status_.pose_read_contended;
      break;
    default:
      break;
  }
  take_goal(now_ns);
  if (ports_.map.try_take()) {
    t.have_map = true;
    t.map_taken_ns = now_ns;
  }
  const bool static_pose = ports_.static_pose.load();
  offer_pose_to_jump_recovery();
  if (t.have_goal && limits_.goal_timeout_s > 0.0 &&
      static_cast<double>(now_ns - t.goal_since_ns) > limits_.goal_timeout_s * 1e9) {
    t.have_goal = false;
    t.goal_expired = true;
    ++status_.goals_expired;
  }
  const auto& pos = t.pose.pose.translation_m;
  const auto& g = ports_.goal.front();
  return {.shutdown = shutdown_.load(std::memory_order_relaxed),
          .have_goal = t.have_goal,
          .goal_expired = t.goal_expired,
          .have_pose = t.have_pose,
          .static_pose = static_pose,
          .pose_received_ns = t.pose.received_ns,
          .odom_hold = t.have_pose && !static_pose &&
                       odom_jump_.standing(t.have_map, ports_.map.front().clears),
          .last_scan_ns = ports_.last_scan_ns.load(),
          .clock_mismatch_ns = ports_.clock_mismatch_ns.load(),
          .have_map = t.have_map,
          .map_taken_ns = t.map_taken_ns,
          .wheels = wheels,
          .wheels_latched = wheels_.faults.latched(),
          .goal_distance_m = std::hypot(g.x_m - pos.x(), g.y_m - pos.y())};
}

void ControlTask::take_goal(std::int64_t now_ns) noexcept {
  if (!ports_.goal.try_take()) return;
  Taken& t = taken_;
  const auto& g = ports_.goal.front();
  t.have_goal = g.active && std::isfinite(g.x_m) && std::isfinite(g.y_m);
  if (g.active && !t.have_goal) ++status_.rejected_inputs;
  t.goal_since_ns = now_ns;
  t.goal_expired = false;
  planner_.reset();  // a new goal: the old warm start points elsewhere
}

// The newest pose against the previous one (odom_jump.hpp), at the fastest
// the wheels are known to go (commanded, and measured when fresh).
void ControlTask::offer_pose_to_jump_recovery() noexcept {
  // A parked robot's one pose cannot jump.
  if (!taken_.have_pose || ports_.static_pose.load()) return;
  const hal::WheelFeedback& fb = wheels_.fb;
  double speed_mps = std::max(std::abs(last_cmd_.left_mps), std::abs(last_cmd_.right_mps));
  if (fb.velocity_fresh()) {
    speed_mps = std::max({speed_mps, std::abs(fb.left_mps()), std::abs(fb.right_mps())});
  }
  const OdomJumpRecovery::Step step = odom_jump_.offer(taken_.pose, speed_mps);
  if (step.jumped) ++status_.odom_jumps;
  if (!step.released) return;
  // Drive on once the mapper shows a map built after its clear.
  if (ports_.map_clears.connected()) ports_.map_clears.store(odom_jump_.clears_asked());
  planner_.reset();
  ++status_.odom_jump_resumes;
}

void ControlTask::count_state(DriveState state) noexcept {
  switch (state) {
    case DriveState::kMapStale:
      ++status_.map_stale_cycles;
      break;
    case DriveState::kDriveFault:
      ++status_.drive_fault_cycles;
      break;
    case DriveState::kCanDown:
    case DriveState::kCanStarting:
      ++status_.can_down_cycles;
      break;
    default:
      break;
  }
  if (state != DriveState::kDriving) ++status_.stops_commanded;
}

// Plan when every input allows it, else a controlled stop from the last command.
WheelSpeeds ControlTask::decide(DriveState& state) noexcept {
  if (state == DriveState::kDriving) return plan(state);
  return controlled_stop_step(last_cmd_, limits_.stop_decel_mps2, limits_.period_s);
}

WheelSpeeds ControlTask::plan(DriveState& state) noexcept {
  const auto& pose = taken_.pose.pose;
  core::VehicleState vs;
  vs.x_m = pose.translation_m.x();
  vs.y_m = pose.translation_m.y();
  vs.yaw_rad = yaw_of(pose);
  // The rollouts start from what the wheels do, not from what they were told.
  const hal::WheelFeedback& fb = wheels_.fb;
  if (fb.velocity_fresh()) {
    vs.v_left_mps = fb.left_mps();
    vs.v_right_mps = fb.right_mps();
    ++status_.feedback_used;
  } else {
    vs.v_left_mps = last_cmd_.left_mps;
    vs.v_right_mps = last_cmd_.right_mps;
    ++status_.feedback_missing;
  }
  const auto& g = ports_.goal.front();
  rt::ScopedStageTimer plan_timer(status_.plan);
  const core::PlanStatus ps = planner_.plan(ports_.map.front(), vs, {g.x_m, g.y_m});
  (void)plan_timer.stop();
  ++status_.plans;
  const core::Trajectory& tr = planner_.trajectory();
  status_.feasible_samples.store(tr.feasible_samples, std::memory_order_relaxed);
  for (int b = 0; b < core::kViolationKinds; ++b) {
    status_.violated_samples[b].store(tr.violated_samples[b], std::memory_order_relaxed);
  }
  if (ps == core::PlanStatus::kAllInfeasible || ps == core::PlanStatus::kBadInput) {
    if (ps == core::PlanStatus::kAllInfeasible) {
      state = DriveState::kPlanInfeasible;
      ++status_.plans_infeasible;
    } else {
      state = DriveState::kBadInput;
      ++status_.plans_bad_input;
    }
    // No rollout is feasible: usually something blocked has just come into
    // view too close to pass. The stop brakes at the wheel limit, the
    // deceleration the planner's stop constraint assumes; a stale input's
    // gentler watchdog.stop_decel_mps2 let the Warthog reach rocks it could
    // have stopped short of (docs/sim.md "The body's reach and braking in
    // time").
    const double decel_mps2 = ps == core::PlanStatus::kAllInfeasible
                                  ? limits_.infeasible_stop_decel_mps2
                                  : limits_.stop_decel_mps2;
    return controlled_stop_step(last_cmd_, decel_mps2, limits_.period_s);
  }
  return {planner_.command_left_mps(), planner_.command_right_mps()};
}

// For every slice newly in the map this command was planned on: from its
// last packet to now (the CAN write just returned).
void ControlTask::time_end_to_end(std::int64_t written_ns) noexcept {
  if (!ports_.arrivals.connected()) return;
  const std::uint64_t newest = ports_.map.front().newest_slice;
  if (newest <= timed_slice_) return;
  // A reader far behind the ring only times what is still there.
  std::uint64_t first = timed_slice_ + 1;
  if (newest - first >= SliceArrivals::kSlots) {
    status_.e2e_unmatched += newest - first - SliceArrivals::kSlots + 1;
    first = newest - SliceArrivals::kSlots + 1;
  }
  for (std::uint64_t s = first; s <= newest; ++s) {
    const std::int64_t at = ports_.arrivals.arrival_ns(s);
    if (at <= 0) {
      ++status_.e2e_unmatched;  // dropped by the LiDAR thread, or not mapped
      continue;
    }
    status_.e2e_ns.record(written_ns - at);
    status_.last_e2e_ns.store(written_ns - at, std::memory_order_relaxed);
    ++status_.e2e_slices;
    if (s == newest) {
      status_.e2e_newest_ns.record(written_ns - at);
      status_.last_e2e_newest_ns.store(written_ns - at, std::memory_order_relaxed);
    }
  }
  timed_slice_ = newest;
}

// The command to the wheel port; what went out (clamped, or zero when
// nothing was sent) is what the next cycle ramps from.
void ControlTask::write_wheels(WheelSpeeds& cmd, bool planned) noexcept {
  hal::WheelCommandSink* sink = wheels_.sink;
  sent_ = sink != nullptr;
  if (sink == nullptr) {
    ++status_.unsent_commands;
    return;
  }
  hal::WheelStatus st;
  rt::ScopedStageTimer write_timer(status_.can_write);
  const hal::WheelIo io = sink->write(cmd.left_mps, cmd.right_mps,
                                      static_cast<double>(write_timer.start_ns()) * 1e-9, st);
  const std::int64_t t1 = write_timer.stop();
  // A refused write is seen by the next read (phase, faults): counted here.
  if (io != hal::WheelIo::kOk) ++status_.wheel_io_errors;
  cmd = {st.left_sent_mps, st.right_sent_mps};
  if (planned && st.sent) {
    time_end_to_end(t1);
  } else {
    // Slices mapped while not driving never reach the wheels by a plan.
    timed_slice_ = ports_.map.front().newest_slice;
  }
}

// The status, the telemetry snapshot and the rollouts: copies, no DDS.
void ControlTask::hand_off(const rt::CycleInfo& info, DriveState state, WheelSpeeds cmd,
                           bool planned) noexcept {
  last_cmd_ = cmd;
  status_.left_mps.store(cmd.left_mps, std::memory_order_relaxed);
  status_.right_mps.store(cmd.right_mps, std::memory_order_relaxed);
  status_.state.store(state, std::memory_order_relaxed);
  ++status_.cycles;
  if (state == DriveState::kShutdown && cmd.left_mps == 0.0 && cmd.right_mps == 0.0) {
    ramped_down_.store(true, std::memory_order_release);
  }
  publish_snapshot(info, state, cmd, planned);
  if (planned) publish_rollouts(info);
  record_flight(info, state, cmd, planned);
}

// At dds.rollouts_rate_hz only: re-integrating count x steps states is the
// control cycle's cost (median 0.19 ms CPU at the defaults, bench_dds
// BM_RolloutsHandOff), into a slot sized at start-up.
void ControlTask::publish_rollouts(const rt::CycleInfo& info) noexcept {
  if (rollouts_.period_ns == 0 || info.wake_ns < rollouts_.next_ns) return;
  rollouts_.next_ns = info.wake_ns + rollouts_.period_ns;
  RolloutSnapshot& r = ports_.rollouts.back();
  r.count = planner_.copy_rollouts(r.points, rollouts_.count, rollouts_.step_stride);
  if (r.count == 0) return;
  r.points_per_rollout = planner_.rollout_points(rollouts_.step_stride);
  r.cycle = status_.cycles.load();
  r.wake_ns = info.wake_ns;
  r.odom_stamp_s = taken_.pose.stamp_s;
  ports_.rollouts.publish();
}

// A copy into the telemetry slot (a few kB, no allocation, no DDS): the
// telemetry thread takes it whenever it runs.
void ControlTask::publish_snapshot(const rt::CycleInfo& info, DriveState state, WheelSpeeds cmd,
                                   bool planned) noexcept {
  if (!ports_.telemetry.connected()) return;
  ControlSnapshot& s = ports_.telemetry.back();
  s.cycle = status_.cycles.load();
  s.wake_ns = info.wake_ns;
  s.state = state;
  s.left_mps = cmd.left_mps;
  s.right_mps = cmd.right_mps;
  s.sent = sent_;
  const OdomSample& pose = taken_.pose;
  s.have_pose = taken_.have_pose;
  const auto& p = pose.pose.translation_m;
  s.x_m = p.x();
  s.y_m = p.y();
  s.yaw_rad = yaw_of(pose.pose);
  s.v_mps = pose.vx_mps;
  s.wz_radps = pose.wz_radps;
  s.odom_stamp_s = pose.stamp_s;
  s.goal_active = taken_.have_goal;
  s.goal_x_m = ports_.goal.front().x_m;
  s.goal_y_m = ports_.goal.front().y_m;
  s.plan_steps = 0;
  s.plan_status = 255;
  if (planned) {
    const core::Trajectory& t = planner_.trajectory();
    s.plan_status = static_cast<std::uint8_t>(t.status);
    s.reaches_goal = t.reaches_goal;
    s.time_to_reach_s = t.time_to_reach_s;
    s.feasible_samples = t.feasible_samples;
    const std::size_t n = std::min(t.points.size(), ControlSnapshot::kMaxPlanSteps);
    s.plan_truncated = n < t.points.size();
    for (std::size_t i = 0; i < n; ++i) {
      const core::TrajectoryPoint& q = t.points[i];
      s.plan[i] = {q.t_s, q.yaw_rad, q.x_m, q.y_m, q.v_mps, static_cast<std::uint8_t>(q.cell)};
    }
    s.plan_steps = static_cast<std::uint32_t>(n);
  }
  ports_.telemetry.publish();
}

}  // namespace ramp::app
