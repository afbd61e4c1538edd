#include "app/runtime/control_task.hpp"

#include <cmath>

#include "ramp/rt/monotonic_clock.hpp"

namespace ramp::app {

ControlTask::ControlTask(const Settings& settings, ControlInputs& inputs, WheelSink* sink)
    : watchdog_(settings.watchdog),
      period_s_(1.0 / settings.planner.rate_hz),
      goal_radius_m_(settings.planner.goal_radius_m),
      inputs_(inputs),
      sink_(sink) {}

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
  }
  const auto stale = [now_ns](std::int64_t t_ns, double timeout_s) {
    return t_ns == 0 || static_cast<double>(now_ns - t_ns) > timeout_s * 1e9;
  };
  if (!have_goal_) return DriveState::kNoGoal;
  if (!have_pose_ || stale(pose_rx_ns_, watchdog_.pose_timeout_s)) return DriveState::kNoPose;
  if (stale(inputs_.last_scan_ns.load(std::memory_order_acquire), watchdog_.lidar_timeout_s)) {
    return DriveState::kNoLidar;
  }
  const auto& pos = inputs_.pose.front().pose.translation_m;
  const auto& g = inputs_.goal.front();
  if (std::hypot(g.x_m - pos.x(), g.y_m - pos.y()) <= goal_radius_m_) {
    return DriveState::kGoalReached;
  }
  return DriveState::kNoMap;  // until a planner cycle produces a command
}

void ControlTask::on_cycle(const rt::CycleInfo& info) noexcept {
  const DriveState state = check_inputs(info.wake_ns);
  WheelSpeeds cmd;
  if (state == DriveState::kDriving) {
    cmd = last_cmd_;
  } else {
    cmd = controlled_stop_step(last_cmd_, watchdog_.stop_decel_mps2, period_s_);
    status_.stops_commanded.fetch_add(1, std::memory_order_relaxed);
  }
  if (sink_ != nullptr && !sink_->send(cmd)) {
    status_.sink_failures.fetch_add(1, std::memory_order_relaxed);
  }
  last_cmd_ = cmd;
  status_.left_mps.store(cmd.left_mps, std::memory_order_relaxed);
  status_.right_mps.store(cmd.right_mps, std::memory_order_relaxed);
  status_.state.store(state, std::memory_order_relaxed);
  status_.cycles.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace ramp::app
