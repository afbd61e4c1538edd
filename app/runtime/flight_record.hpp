// One control cycle as the flight recorder keeps it: what the cycle saw
// (inputs and their ages), decided and commanded, in a fixed-size record
// described once by visit() (the file carries that description, see
// ramp/rt/record_schema.hpp, so `ramp recorder` decodes any file by it).
#pragma once

#include <cstdint>

#include "app/runtime/stop_reason.hpp"
#include "ramp/hal/can/wheel_feedback.hpp"

namespace ramp::app {

struct FlightRecord {
  std::uint64_t cycle = 0;
  std::int64_t wake_ns = 0;      // CLOCK_MONOTONIC (the file header maps it to wall time)
  double odom_stamp_s = 0.0;     // the pose planned from, data clock
  float pose_age_s = -1.0f;      // since the pose was received (-1: never)
  float scan_age_s = -1.0f;      // since the newest LiDAR slice
  float map_age_s = -1.0f;       // since the control cycle last took a new map
  std::uint8_t drive_state = 0;  // DriveState: why it drives or stops
  std::uint8_t have_pose = 0;
  std::uint8_t goal_active = 0;
  std::uint8_t sent = 0;  // the command reached a wheel sink
  double x_m = 0.0, y_m = 0.0;
  float yaw_rad = 0.0f, v_mps = 0.0f, wz_radps = 0.0f;
  double goal_x_m = 0.0, goal_y_m = 0.0;
  float cmd_left_mps = 0.0f, cmd_right_mps = 0.0f;  // commanded this cycle
  std::uint8_t wheel_phase = 0;                     // hal::WheelPhase
  std::uint8_t feedback_fresh = 0;
  std::uint8_t plan_status = 255;  // core::PlanStatus; 255: did not plan
  std::uint8_t reaches_goal = 0;
  float wheel_left_mps = 0.0f, wheel_right_mps = 0.0f;  // measured by the drives
  std::int32_t feasible_samples = 0;
  float time_to_reach_s = 0.0f;
  float plan_ms = -1.0f;       // planner time this cycle (-1: did not plan)
  float can_write_ms = -1.0f;  // wheel driver write (-1: none)
  float cycle_ms = 0.0f;       // wake-up to the end of the cycle's work

  template <class V>
  void visit(V& v) const {
    v.field("cycle", cycle, "", "control cycle number");
    v.field("wake_ns", wake_ns, "ns", "cycle wake-up, CLOCK_MONOTONIC");
    v.field("odom_stamp_s", odom_stamp_s, "s", "stamp of the pose planned from (data clock)");
    v.field("pose_age_s", pose_age_s, "s", "since the pose was received (-1: never)");
    v.field("scan_age_s", scan_age_s, "s",
            "since the newest LiDAR slice at wake-up (-1: never; below 0: it arrived during the "
            "cycle)");
    v.field("map_age_s", map_age_s, "s", "since a new map was taken (-1: never)");
    v.label("drive_state", drive_state, drive_state_label, "why the robot drives or stops");
    v.field("have_pose", have_pose, "", "a pose was ever taken");
    v.field("goal_active", goal_active, "", "a goal is held");
    v.field("sent", sent, "", "the command reached a wheel sink");
    v.field("x_m", x_m, "m", "base_link in odom");
    v.field("y_m", y_m, "m", "base_link in odom");
    v.field("yaw_rad", yaw_rad, "rad", "heading in odom");
    v.field("v_mps", v_mps, "m/s", "odometry forward speed");
    v.field("wz_radps", wz_radps, "rad/s", "odometry yaw rate");
    v.field("goal_x_m", goal_x_m, "m", "goal in odom");
    v.field("goal_y_m", goal_y_m, "m", "goal in odom");
    v.field("cmd_left_mps", cmd_left_mps, "m/s", "left wheel command");
    v.field("cmd_right_mps", cmd_right_mps, "m/s", "right wheel command");
    v.label("wheel_phase", wheel_phase, wheel_phase_label, "the wheel driver's phase");
    v.field("feedback_fresh", feedback_fresh, "", "both drives' velocity feedback fresh");
    v.field("plan_status", plan_status, "", "core::PlanStatus (255: did not plan)");
    v.field("reaches_goal", reaches_goal, "", "the plan reaches the goal");
    v.field("wheel_left_mps", wheel_left_mps, "m/s", "left wheel speed measured by its drive");
    v.field("wheel_right_mps", wheel_right_mps, "m/s", "right wheel speed measured by its drive");
    v.field("feasible_samples", feasible_samples, "", "feasible rollouts of the plan");
    v.field("time_to_reach_s", time_to_reach_s, "s", "the plan's time to the goal");
    v.field("plan_ms", plan_ms, "ms", "planner time this cycle (-1: did not plan)");
    v.field("can_write_ms", can_write_ms, "ms", "wheel driver write (-1: none)");
    v.field("cycle_ms", cycle_ms, "ms", "wake-up to the end of the cycle's work");
  }

  static const char* drive_state_label(int i) noexcept {
    return drive_state_name(static_cast<DriveState>(i));
  }
  static const char* wheel_phase_label(int i) noexcept {
    return hal::to_string(static_cast<hal::WheelPhase>(i));
  }
};

}  // namespace ramp::app
