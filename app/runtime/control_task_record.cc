// The control cycle as the flight recorder keeps it: read from the cycle's
// own state after the command was written, copied into one fixed record.
#include "app/runtime/control_task.hpp"
#include "app/runtime/pose_provider.hpp"
#include "ramp/rt/monotonic_clock.hpp"

namespace ramp::app {
namespace {

float age_s(std::int64_t now_ns, std::int64_t then_ns) noexcept {
  return then_ns == 0 ? -1.0f : static_cast<float>(static_cast<double>(now_ns - then_ns) * 1e-9);
}

float ms_or_none(std::int64_t ns) noexcept {
  return ns < 0 ? -1.0f : static_cast<float>(static_cast<double>(ns) * 1e-6);
}

}  // namespace

void ControlTask::record_flight(const rt::CycleInfo& info, DriveState state, WheelSpeeds cmd,
                                bool planned) noexcept {
  FlightRecorder* rec = ports_.recorder;
  if (rec == nullptr || !rec->active()) return;
  FlightRecord r;
  const std::int64_t now = info.wake_ns;
  r.cycle = status_.cycles.load();
  r.wake_ns = now;
  r.odom_stamp_s = taken_.pose.stamp_s;
  r.pose_age_s = taken_.have_pose ? age_s(now, taken_.pose.received_ns) : -1.0f;
  r.scan_age_s = age_s(now, ports_.last_scan_ns.load());
  r.map_age_s = taken_.have_map ? age_s(now, taken_.map_taken_ns) : -1.0f;
  r.drive_state = static_cast<std::uint8_t>(state);
  r.have_pose = taken_.have_pose;
  r.goal_active = taken_.have_goal;
  r.sent = sent_;
  const auto& p = taken_.pose.pose.translation_m;
  r.x_m = p.x();
  r.y_m = p.y();
  r.yaw_rad = static_cast<float>(yaw_of(taken_.pose.pose));
  r.v_mps = static_cast<float>(taken_.pose.vx_mps);
  r.wz_radps = static_cast<float>(taken_.pose.wz_radps);
  r.goal_x_m = ports_.goal.front().x_m;
  r.goal_y_m = ports_.goal.front().y_m;
  r.cmd_left_mps = static_cast<float>(cmd.left_mps);
  r.cmd_right_mps = static_cast<float>(cmd.right_mps);
  r.wheel_phase = static_cast<std::uint8_t>(status_.wheels.phase.load(std::memory_order_relaxed));
  r.feedback_fresh = wheels_.fb.velocity_fresh();
  r.wheel_left_mps = static_cast<float>(wheels_.fb.left_mps());
  r.wheel_right_mps = static_cast<float>(wheels_.fb.right_mps());
  if (planned) {
    const core::Trajectory& t = planner_.trajectory();
    r.plan_status = static_cast<std::uint8_t>(t.status);
    r.reaches_goal = t.reaches_goal;
    r.feasible_samples = t.feasible_samples;
    r.time_to_reach_s = t.time_to_reach_s;
    r.plan_ms = ms_or_none(status_.plan.last());
  }
  if (sent_) r.can_write_ms = ms_or_none(status_.can_write.last());
  r.cycle_ms = static_cast<float>(static_cast<double>(rt::monotonic_now_ns() - now) * 1e-6);
  rec->append(r);
}

}  // namespace ramp::app
