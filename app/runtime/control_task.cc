#include "app/runtime/control_task.hpp"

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
  if (inputs_.pose.try_take()) {
    const auto& p = inputs_.pose.front();
    if (!p.pose.translation_m.allFinite() || !p.pose.rotation.coeffs().allFinite()) {
      status_.rejected_inputs.fetch_add(1, std::memory_order_relaxed);
      have_pose_ = false;
      return DriveState::kBadInput;
    }
    have_pose_ = true;
    pose_rx_ns_ = now_ns;
  }
  if (inputs_.goal.try_take()) {
    const auto& g = inputs_.goal.front();
    have_goal_ = std::isfinite(g.x_m) && std::isfinite(g.y_m);
    if (!have_goal_) status_.rejected_inputs.fetch_add(1, std::memory_order_relaxed);
    planner_.reset();  // a new goal: the old warm start points elsewhere
  }
  if (inputs_.map.try_take()) have_map_ = true;

  const auto stale = [now_ns](std::int64_t t_ns, double timeout_s) {
    return t_ns == 0 || static_cast<double>(now_ns - t_ns) > timeout_s * 1e9;
  };
  if (!have_goal_) return DriveState::kNoGoal;
  if (!have_pose_ || (!inputs_.static_pose && stale(pose_rx_ns_, watchdog_.pose_timeout_s))) {
    return DriveState::kNoPose;
  }
  if (stale(inputs_.last_scan_ns.load(std::memory_order_acquire), watchdog_.lidar_timeout_s)) {
    return DriveState::kNoLidar;
  }
  if (!have_map_) return DriveState::kNoMap;
  if (wheels_ != nullptr && wheels_->state() == hal::WheelState::kFault) {
    return DriveState::kCanDown;
  }
  const auto& pos = inputs_.pose.front().pose.translation_m;
  const auto& g = inputs_.goal.front();
  if (std::hypot(g.x_m - pos.x(), g.y_m - pos.y()) <= goal_radius_m_) {
    return DriveState::kGoalReached;
  }
  return DriveState::kDriving;
}

WheelSpeeds ControlTask::plan(DriveState& state) noexcept {
  const auto& pose = inputs_.pose.front().pose;
  core::VehicleState vs;
  vs.x_m = pose.translation_m.x();
  vs.y_m = pose.translation_m.y();
  vs.yaw_rad = yaw_of(pose);
  vs.v_left_mps = last_cmd_.left_mps;
  vs.v_right_mps = last_cmd_.right_mps;
  const auto& g = inputs_.goal.front();
  const std::int64_t t0 = rt::monotonic_now_ns();
  const core::PlanStatus ps = planner_.plan(inputs_.map.front(), vs, {g.x_m, g.y_m});
  status_.plan_ns.record(rt::monotonic_now_ns() - t0);
  status_.plans.fetch_add(1, std::memory_order_relaxed);
  status_.feasible_samples.store(planner_.trajectory().feasible_samples,
                                 std::memory_order_relaxed);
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
  if (state == DriveState::kDriving) {
    cmd = plan(state);
  } else {
    cmd = controlled_stop_step(last_cmd_, watchdog_.stop_decel_mps2, period_s_);
  }
  if (state != DriveState::kDriving) status_.stops_commanded.fetch_add(1, std::memory_order_relaxed);
  if (wheels_ != nullptr) {
    const auto st = wheels_->command(cmd.left_mps, cmd.right_mps,
                                     static_cast<double>(info.wake_ns) * 1e-9);
    cmd = {st.left_sent_mps, st.right_sent_mps};
  } else {
    status_.unsent_commands.fetch_add(1, std::memory_order_relaxed);
  }
  last_cmd_ = cmd;
  status_.left_mps.store(cmd.left_mps, std::memory_order_relaxed);
  status_.right_mps.store(cmd.right_mps, std::memory_order_relaxed);
  status_.state.store(state, std::memory_order_relaxed);
  status_.cycles.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace ramp::app
