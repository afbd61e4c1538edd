#include "app/runtime/input_gate.hpp"

#include <cmath>

namespace ramp::app {

InputGate::InputGate(const Settings& settings, PoseHistory& poses, rt::Mailbox<Goal>& goal_out,
                     std::atomic<bool>& static_pose)
    : odom_rules_{settings.dds.odom_frame_id, settings.dds.base_frame_id,
                  settings.dds.odom_max_age_s},
      goal_rules_{settings.dds.goals_enabled, settings.dds.odom_frame_id,
                  settings.dds.goal_max_distance_m > 0.0 ? settings.dds.goal_max_distance_m
                                                         : 0.5 * settings.map.size_m},
      poses_(poses),
      goal_out_(goal_out),
      static_pose_(static_pose),
      newest_stamp_s_(-INFINITY) {}

OdomVerdict InputGate::on_odometry(const OdomInput& in, double now_s) noexcept {
  // A static pose (replay, bench) was pushed with stamp 0; real odometry
  // replaces it, whatever clock its stamps use.
  const bool was_static = static_pose_.load(std::memory_order_relaxed);
  OdomVerdict v = check_odometry(in, odom_rules_, was_static ? -INFINITY : newest_stamp_s_, now_s);
  if (v == OdomVerdict::kAccepted && poses_.push(in.sample) != PushStatus::kOk) {
    v = OdomVerdict::kBackwards;  // the history's own order check (same rule)
  }
  ++counters_.odom[static_cast<std::size_t>(v)];
  if (v == OdomVerdict::kAccepted) {
    newest_stamp_s_ = in.sample.stamp_s;
    counters_.newest_odom_stamp_s.store(newest_stamp_s_, std::memory_order_relaxed);
    if (was_static) static_pose_.store(false, std::memory_order_release);
  }
  return v;
}

GoalVerdict InputGate::on_goal(const GoalInput& in) noexcept {
  OdomSample now;
  const bool have_pose = poses_.latest(now) == ReadStatus::kOk;
  const double x = have_pose ? now.pose.translation_m.x() : 0.0;
  const double y = have_pose ? now.pose.translation_m.y() : 0.0;
  const GoalVerdict v = check_goal(in, goal_rules_, x, y);
  ++counters_.goal[static_cast<std::size_t>(v)];
  counters_.last_goal_verdict.store(v, std::memory_order_relaxed);
  if (v == GoalVerdict::kAccepted) {
    goal_out_.back() = Goal{in.x_m, in.y_m, true};
    goal_out_.publish();
  }
  return v;
}

void InputGate::on_cancel() noexcept {
  ++counters_.cancels;
  goal_out_.back() = Goal{0.0, 0.0, false};
  goal_out_.publish();
}

}  // namespace ramp::app
