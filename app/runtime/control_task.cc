#include "app/runtime/control_task.hpp"

#include <algorithm>
#include <cmath>

#include "app/runtime/pose_provider.hpp"
#include "ramp/rt/monotonic_clock.hpp"

namespace ramp::app {

ControlTask::ControlTask(const Settings& settings, ControlInputs& inputs, core::Planner& planner,
                         hal::WheelCommandSink* wheels)
    : watchdog_(settings.watchdog),
      period_s_(1.0 / settings.planner.rate_hz),
      goal_radius_m_(settings.planner.goal_radius_m),
      inputs_(inputs),
      planner_(planner),
      wheels_(wheels) {}

DriveState ControlTask::check_inputs(std::int64_t now_ns) noexcept {
  // The pose history rejected non-finite and backwards samples at the input;
  // here only the newest one matters.
  switch (inputs_.poses.latest(pose_)) {
    case ReadStatus::kOk:
      have_pose_ = true;
      break;
    case ReadStatus::kContended:  // keep the previous sample; staleness still applies
      status_.pose_read_contended.fetch_add(1, std::memory_order_relaxed);
      break;
    default:
      break;
  }
  if (inputs_.goal.try_take()) {
    const auto& g = inputs_.goal.front();
    have_goal_ = g.active && std::isfinite(g.x_m) && std::isfinite(g.y_m);
    if (g.active && !have_goal_) status_.rejected_inputs.fetch_add(1, std::memory_order_relaxed);
    planner_.reset();  // a new goal: the old warm start points elsewhere
  }
  if (inputs_.map.try_take()) have_map_ = true;

  const auto stale = [now_ns](std::int64_t t_ns, double timeout_s) {
    return t_ns == 0 || static_cast<double>(now_ns - t_ns) > timeout_s * 1e9;
  };
  if (!have_goal_) return DriveState::kNoGoal;
  if (!have_pose_ || (!inputs_.static_pose.load(std::memory_order_acquire) &&
                      stale(pose_.received_ns, watchdog_.pose_timeout_s))) {
    return DriveState::kNoPose;
  }
  if (stale(inputs_.last_scan_ns.load(std::memory_order_acquire), watchdog_.lidar_timeout_s)) {
    return DriveState::kNoLidar;
  }
  const std::int64_t mismatch_ns = inputs_.clock_mismatch_ns.load(std::memory_order_acquire);
  if (mismatch_ns != 0 && !stale(mismatch_ns, watchdog_.lidar_timeout_s)) {
    return DriveState::kClockMismatch;
  }
  if (!have_map_) return DriveState::kNoMap;
  if (wheels_ != nullptr && wheels_->state() == hal::WheelState::kFault) {
    return DriveState::kCanDown;
  }
  const auto& pos = pose_.pose.translation_m;
  const auto& g = inputs_.goal.front();
  if (std::hypot(g.x_m - pos.x(), g.y_m - pos.y()) <= goal_radius_m_) {
    return DriveState::kGoalReached;
  }
  return DriveState::kDriving;
}

WheelSpeeds ControlTask::plan(DriveState& state) noexcept {
  const auto& pose = pose_.pose;
  core::VehicleState vs;
  vs.x_m = pose.translation_m.x();
  vs.y_m = pose.translation_m.y();
  vs.yaw_rad = yaw_of(pose);
  vs.v_left_mps = last_cmd_.left_mps;
  vs.v_right_mps = last_cmd_.right_mps;
  const auto& g = inputs_.goal.front();
  const std::int64_t t0 = rt::monotonic_now_ns();
  const core::PlanStatus ps = planner_.plan(inputs_.map.front(), vs, {g.x_m, g.y_m});
  const std::int64_t plan_ns = rt::monotonic_now_ns() - t0;
  status_.plan_ns.record(plan_ns);
  status_.last_plan_ns.store(plan_ns, std::memory_order_relaxed);
  status_.plans.fetch_add(1, std::memory_order_relaxed);
  status_.feasible_samples.store(planner_.trajectory().feasible_samples, std::memory_order_relaxed);
  if (ps == core::PlanStatus::kAllInfeasible) {
    state = DriveState::kPlanInfeasible;
    status_.plans_infeasible.fetch_add(1, std::memory_order_relaxed);
  } else if (ps == core::PlanStatus::kBadInput) {
    state = DriveState::kBadInput;
  }
  // On a stop the planner's own trajectory already ramps the wheels down.
  return {planner_.command_left_mps(), planner_.command_right_mps()};
}

void ControlTask::on_cycle(const rt::CycleInfo& info) noexcept {
  DriveState state = check_inputs(info.wake_ns);
  WheelSpeeds cmd;
  const bool planned = state == DriveState::kDriving;
  if (planned) {
    cmd = plan(state);
  } else {
    cmd = controlled_stop_step(last_cmd_, watchdog_.stop_decel_mps2, period_s_);
  }
  if (state != DriveState::kDriving)
    status_.stops_commanded.fetch_add(1, std::memory_order_relaxed);
  sent_ = wheels_ != nullptr;
  if (wheels_ != nullptr) {
    const auto st =
        wheels_->command(cmd.left_mps, cmd.right_mps, static_cast<double>(info.wake_ns) * 1e-9);
    cmd = {st.left_sent_mps, st.right_sent_mps};
  } else {
    status_.unsent_commands.fetch_add(1, std::memory_order_relaxed);
  }
  last_cmd_ = cmd;
  status_.left_mps.store(cmd.left_mps, std::memory_order_relaxed);
  status_.right_mps.store(cmd.right_mps, std::memory_order_relaxed);
  status_.state.store(state, std::memory_order_relaxed);
  status_.cycles.fetch_add(1, std::memory_order_relaxed);
  publish_snapshot(info, state, cmd, planned);
}

// A copy into the telemetry slot (a few kB, no allocation, no DDS): the
// telemetry thread takes it whenever it runs.
void ControlTask::publish_snapshot(const rt::CycleInfo& info, DriveState state, WheelSpeeds cmd,
                                   bool planned) noexcept {
  ControlSnapshot& s = inputs_.telemetry.back();
  s.cycle = status_.cycles.load(std::memory_order_relaxed);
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
  s.goal_x_m = inputs_.goal.front().x_m;
  s.goal_y_m = inputs_.goal.front().y_m;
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
  inputs_.telemetry.publish();
}

}  // namespace ramp::app
