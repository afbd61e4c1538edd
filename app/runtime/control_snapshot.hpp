// What the control cycle hands to the telemetry thread every cycle: one
// fixed-size copy into a triple-buffer slot (rt::Mailbox), so publishing
// never reaches back into the real-time thread. A slot the telemetry thread
// did not take is overwritten; `cycle` numbers make the drops countable.
#pragma once

#include <array>
#include <cstdint>

#include "app/runtime/stop_reason.hpp"

namespace ramp::app {

struct PlanStepSnapshot {
  float t_s = 0.0f;
  float yaw_rad = 0.0f;
  double x_m = 0.0;
  double y_m = 0.0;
  float v_mps = 0.0f;
  std::uint8_t cell = 0;  // core::CellState of the input map
};

struct ControlSnapshot {
  // The planner's default horizon is 10 s at 20 Hz = 201 states; longer plans
  // are truncated for telemetry (plan_truncated says so).
  static constexpr std::size_t kMaxPlanSteps = 512;

  std::uint64_t cycle = 0;
  std::int64_t wake_ns = 0;  // CLOCK_MONOTONIC
  DriveState state = DriveState::kNoGoal;
  double left_mps = 0.0, right_mps = 0.0;  // commanded this cycle
  bool sent = false;                       // reached a wheel sink
  bool have_pose = false;
  double x_m = 0.0, y_m = 0.0, yaw_rad = 0.0, v_mps = 0.0, wz_radps = 0.0;
  double odom_stamp_s = 0.0;  // the pose the cycle planned from (data clock)
  bool goal_active = false;
  double goal_x_m = 0.0, goal_y_m = 0.0;
  // The plan of this cycle; plan_status 255 when the cycle did not plan.
  std::uint8_t plan_status = 255;
  bool reaches_goal = false;
  bool plan_truncated = false;
  float time_to_reach_s = 0.0f;
  int feasible_samples = 0;
  std::uint32_t plan_steps = 0;
  std::array<PlanStepSnapshot, kMaxPlanSteps> plan{};
};

}  // namespace ramp::app
