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
    : watchdog_(settings.watchdog),
      period_s_(1.0 / settings.planner.rate_hz),
      infeasible_stop_decel_mps2_(settings.vehicle.brake_decel_mps2()),
      goal_radius_m_(settings.planner.goal_radius_m),
      rollouts_period_ns_(ports.rollouts.connected() && settings.dds.rollouts_rate_hz > 0.0
                              ? static_cast<std::int64_t>(1e9 / settings.dds.rollouts_rate_hz)
                              : 0),
      rollouts_count_(std::min(settings.dds.rollouts_count, planner.samples())),
      rollouts_step_stride_(settings.dds.rollouts_step_stride),
      ports_(std::move(ports)),
      thread_{.name = "ramp-plan",
              .cpu = settings.runtime.planner_cpu,
              .fifo_priority = settings.runtime.planner_priority},
      period_ns_(static_cast<std::int64_t>(1e9 / settings.planner.rate_hz)),
      planner_(planner),
      wheels_(wheels),
      odom_jump_({.margin_m = settings.watchdog.odom_jump_m,
                  .resume_s = settings.watchdog.odom_jump_resume_s,
                  .max_speed_mps = settings.vehicle.max_wheel_speed_mps,
                  .max_accel_mps2 = settings.vehicle.max_wheel_accel_mps2}) {
  if (rollouts_period_ns_ == 0) return;
  const auto n = static_cast<std::size_t>(rollouts_count_) *
                 static_cast<std::size_t>(planner.rollout_points(rollouts_step_stride_));
  ports_.rollouts.init([n](RolloutSnapshot& r) { r.points.resize(n); });
}

DriveState ControlTask::check_inputs(std::int64_t now_ns) noexcept {
  // The pose history rejected non-finite and backwards samples at the input;
  // here only the newest one matters.
  switch (ports_.poses.latest(pose_)) {
    case ReadStatus::kOk:
      have_pose_ = true;
      break;
    case ReadStatus::kContended:  // keep the previous sample; staleness still applies
      ++status_.pose_read_contended;
      break;
    default:
      break;
  }
  if (ports_.goal.try_take()) {
    const auto& g = ports_.goal.front();
    have_goal_ = g.active && std::isfinite(g.x_m) && std::isfinite(g.y_m);
    if (g.active && !have_goal_) ++status_.rejected_inputs;
    goal_since_ns_ = now_ns;
    goal_expired_ = false;
    planner_.reset();  // a new goal: the old warm start points elsewhere
  }
  if (ports_.map.try_take()) {
    have_map_ = true;
    map_taken_ns_ = now_ns;
  }
  const bool jumped = odom_jumped();

  const auto stale = [now_ns](std::int64_t t_ns, double timeout_s) {
    return t_ns == 0 || static_cast<double>(now_ns - t_ns) > timeout_s * 1e9;
  };
  if (have_goal_ && watchdog_.goal_timeout_s > 0.0 &&
      static_cast<double>(now_ns - goal_since_ns_) > watchdog_.goal_timeout_s * 1e9) {
    have_goal_ = false;
    goal_expired_ = true;
    ++status_.goals_expired;
  }
  if (!have_goal_) return goal_expired_ ? DriveState::kGoalExpired : DriveState::kNoGoal;
  if (!have_pose_ ||
      (!ports_.static_pose.load() && stale(pose_.received_ns, watchdog_.pose_timeout_s))) {
    return DriveState::kNoPose;
  }
  if (jumped) return DriveState::kOdomJump;
  if (stale(ports_.last_scan_ns.load(), watchdog_.lidar_timeout_s)) {
    return DriveState::kNoLidar;
  }
  const std::int64_t mismatch_ns = ports_.clock_mismatch_ns.load();
  if (mismatch_ns != 0 && !stale(mismatch_ns, watchdog_.lidar_timeout_s)) {
    return DriveState::kClockMismatch;
  }
  if (!have_map_) return DriveState::kNoMap;
  // The mapper publishes a map for every slice it maps: slices arriving
  // (the LiDAR is fresh) without new maps is a stalled mapper.
  if (static_cast<double>(now_ns - map_taken_ns_) > watchdog_.map_timeout_s * 1e9) {
    ++status_.map_stale_cycles;
    return DriveState::kMapStale;
  }
  const DriveState w = check_wheels();
  if (w != DriveState::kDriving) return w;
  const auto& pos = pose_.pose.translation_m;
  const auto& g = ports_.goal.front();
  if (std::hypot(g.x_m - pos.x(), g.y_m - pos.y()) <= goal_radius_m_) {
    return DriveState::kGoalReached;
  }
  return DriveState::kDriving;
}

bool ControlTask::odom_jumped() noexcept {
  // A parked robot's one pose cannot jump.
  if (!have_pose_ || ports_.static_pose.load()) return false;
  double speed_mps = std::max(std::abs(last_cmd_.left_mps), std::abs(last_cmd_.right_mps));
  if (fb_.velocity_fresh()) {
    speed_mps = std::max({speed_mps, std::abs(fb_.left_mps()), std::abs(fb_.right_mps())});
  }
  if (odom_jump_.offer(pose_, speed_mps) == PoseStep::kJump) ++status_.odom_jumps;
  if (odom_jump_.holding()) return true;
  if (odom_jump_.releases() > map_clears_asked_) {
    // Consistent again: the old map and warm start are in the frame before
    // the jump. Drive on once the mapper shows a map built after its clear.
    map_clears_asked_ = odom_jump_.releases();
    if (ports_.map_clears.connected()) ports_.map_clears.store(map_clears_asked_);
    planner_.reset();
    ++status_.odom_jump_resumes;
  }
  return map_clears_asked_ > 0 && (!have_map_ || ports_.map.front().clears < map_clears_asked_);
}

// The drives as read() left them: only operational drives are driven.
DriveState ControlTask::check_wheels() noexcept {
  if (wheels_ == nullptr) return DriveState::kDriving;
  switch (wheels_->wheel_phase()) {
    case hal::WheelPhase::kOperational:
      return DriveState::kDriving;
    case hal::WheelPhase::kFault:
      ++status_.drive_fault_cycles;
      return DriveState::kDriveFault;
    case hal::WheelPhase::kRecovering:
      // Never up yet: no peer at start-up is waiting, not a lost link.
      ++status_.can_down_cycles;
      return wheels_up_once_ ? DriveState::kCanDown : DriveState::kCanStarting;
    case hal::WheelPhase::kInactive:
    case hal::WheelPhase::kBringUp:
      ++status_.can_down_cycles;
      return DriveState::kCanStarting;
  }
  return DriveState::kCanDown;
}

WheelSpeeds ControlTask::plan(DriveState& state) noexcept {
  const auto& pose = pose_.pose;
  core::VehicleState vs;
  vs.x_m = pose.translation_m.x();
  vs.y_m = pose.translation_m.y();
  vs.yaw_rad = yaw_of(pose);
  // The rollouts start from what the wheels do, not from what they were told.
  if (fb_.velocity_fresh()) {
    vs.v_left_mps = fb_.left_mps();
    vs.v_right_mps = fb_.right_mps();
    ++status_.feedback_used;
  } else {
    vs.v_left_mps = last_cmd_.left_mps;
    vs.v_right_mps = last_cmd_.right_mps;
    ++status_.feedback_missing;
  }
  const auto& g = ports_.goal.front();
  const std::int64_t t0 = rt::monotonic_now_ns();
  const core::PlanStatus ps = planner_.plan(ports_.map.front(), vs, {g.x_m, g.y_m});
  const std::int64_t plan_ns = rt::monotonic_now_ns() - t0;
  status_.plan_ns.record(plan_ns);
  status_.last_plan_ns.store(plan_ns, std::memory_order_relaxed);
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
    const double decel_mps2 = ps == core::PlanStatus::kAllInfeasible ? infeasible_stop_decel_mps2_
                                                                     : watchdog_.stop_decel_mps2;
    return controlled_stop_step(last_cmd_, decel_mps2, period_s_);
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
  }
  timed_slice_ = newest;
}

void ControlTask::command_wheels(WheelSpeeds& cmd, bool planned) noexcept {
  sent_ = wheels_ != nullptr;
  if (wheels_ == nullptr) {
    ++status_.unsent_commands;
    return;
  }
  hal::WheelStatus st;
  const std::int64_t t0 = rt::monotonic_now_ns();
  (void)wheels_->write(cmd.left_mps, cmd.right_mps, static_cast<double>(t0) * 1e-9, st);
  const std::int64_t t1 = rt::monotonic_now_ns();
  status_.can_write_ns.record(t1 - t0);
  status_.last_can_write_ns.store(t1 - t0, std::memory_order_relaxed);
  cmd = {st.left_sent_mps, st.right_sent_mps};
  if (planned && st.sent) {
    time_end_to_end(t1);
  } else {
    // Slices mapped while not driving never reach the wheels by a plan.
    timed_slice_ = ports_.map.front().newest_slice;
  }
}

void ControlTask::on_cycle(const rt::CycleInfo& info) noexcept {
  if (wheels_ != nullptr) {
    const double now_s = static_cast<double>(info.wake_ns) * 1e-9;
    if (!activated_) {
      wheels_->activate(now_s);
      activated_ = true;
    }
    (void)wheels_->read(now_s, fb_);  // the phase says what the result would
    const hal::WheelPhase phase = wheels_->wheel_phase();
    if (phase == hal::WheelPhase::kOperational) wheels_up_once_ = true;
    status_.wheels.publish(fb_, phase);
  }
  DriveState state = check_inputs(info.wake_ns);
  WheelSpeeds cmd;
  const bool planned = state == DriveState::kDriving;
  if (planned) {
    cmd = plan(state);
  } else {
    cmd = controlled_stop_step(last_cmd_, watchdog_.stop_decel_mps2, period_s_);
  }
  if (state != DriveState::kDriving) ++status_.stops_commanded;
  command_wheels(cmd, planned && state == DriveState::kDriving);
  last_cmd_ = cmd;
  status_.left_mps.store(cmd.left_mps, std::memory_order_relaxed);
  status_.right_mps.store(cmd.right_mps, std::memory_order_relaxed);
  status_.state.store(state, std::memory_order_relaxed);
  ++status_.cycles;
  publish_snapshot(info, state, cmd, planned);
  if (planned) publish_rollouts(info);
  record_flight(info, state, cmd, planned);
}

// At dds.rollouts_rate_hz only: re-integrating count x steps states is the
// control cycle's cost (median 0.19 ms CPU at the defaults, bench_dds
// BM_RolloutsHandOff), into a slot sized at start-up.
void ControlTask::publish_rollouts(const rt::CycleInfo& info) noexcept {
  if (rollouts_period_ns_ == 0 || info.wake_ns < next_rollouts_ns_) return;
  next_rollouts_ns_ = info.wake_ns + rollouts_period_ns_;
  RolloutSnapshot& r = ports_.rollouts.back();
  r.count = planner_.copy_rollouts(r.points, rollouts_count_, rollouts_step_stride_);
  if (r.count == 0) return;
  r.points_per_rollout = planner_.rollout_points(rollouts_step_stride_);
  r.cycle = status_.cycles.load();
  r.wake_ns = info.wake_ns;
  r.odom_stamp_s = pose_.stamp_s;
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
  s.have_pose = have_pose_;
  const auto& p = pose_.pose.translation_m;
  s.x_m = p.x();
  s.y_m = p.y();
  s.yaw_rad = yaw_of(pose_.pose);
  s.v_mps = pose_.vx_mps;
  s.wz_radps = pose_.wz_radps;
  s.odom_stamp_s = pose_.stamp_s;
  s.goal_active = have_goal_;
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
