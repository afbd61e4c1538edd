// What the planner hands out: the chosen trajectory, sampled every rollout
// step, and the wheel command to send now.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "ramp/core/terrain_map.hpp"

namespace ramp::core {

// Skid-steer state at the start of a cycle, odom frame (REP-103).
struct VehicleState {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
  double v_left_mps = 0.0;  // current wheel (track) speeds
  double v_right_mps = 0.0;
};

struct GoalPoint {
  double x_m = 0.0;
  double y_m = 0.0;
};

enum class PlanStatus : std::uint8_t {
  kOk,             // a feasible plan; send command()
  kAllInfeasible,  // every rollout broke a hard constraint: controlled stop
  kBadInput        // non-finite state or goal, or a malformed map: controlled stop
};

// Why a rollout is infeasible (bit set).
enum RolloutViolation : std::uint32_t {
  kViolationBlocked = 1u,   // occupied cell (or unknown, where impenetrable)
  kViolationTooSteep = 2u,  // xi > lambda1
  kViolationHeading = 4u,   // theta > lambda2 or sides apart (risk) where xi >= xi_min
  kViolationTip = 8u,       // v^2 / R > lambda3 W g / (2 h)
  kViolationNoStop = 16u,   // braking from the last state would hit a blocked cell
};
inline constexpr int kViolationKinds = 5;  // bits of the kViolation* values
inline constexpr const char* kViolationNames[kViolationKinds] = {"blocked", "too_steep", "heading",
                                                                 "tip", "no_stop"};

struct TrajectoryPoint {
  float t_s = 0.0f;
  double x_m = 0.0;
  double y_m = 0.0;
  float yaw_rad = 0.0f;      // wrapped to [-pi, pi]
  float v_mps = 0.0f;        // (v_left + v_right) / 2
  float omega_radps = 0.0f;  // (v_right - v_left) / B_eff
  float v_left_mps = 0.0f;   // wheel speeds in this state (commanded in the step before)
  float v_right_mps = 0.0f;
  CellState cell = CellState::kUnknown;  // of the input map; outside = unknown
  float slope_rad = NAN;                 // of the input map; NaN = unsupported
};

// points[0] is the current state, points[i] the state after i steps of dt_s.
// The command to send now is points[1]'s wheel speeds.
struct Trajectory {
  PlanStatus status = PlanStatus::kBadInput;
  float cost = 0.0f;  // of the returned trajectory (+inf for a stop)
  bool reaches_goal = false;
  float time_to_reach_s = 0.0f;
  int feasible_samples = 0;  // in the last iteration
  // Samples of the last iteration that broke each constraint (index: bit of
  // kViolation*; a sample may count in several).
  std::array<int, kViolationKinds> violated_samples{};
  float dt_s = 0.05f;
  std::vector<TrajectoryPoint> points;  // sized steps + 1 at construction
};

// The objective of one rollout, term by term (equation (1) for kRamp).
struct RolloutCost {
  // kOk: costed (feasible or not, see violations). kBadInput: nothing was run
  // (non-finite state or goal, no controls, empty or malformed map); total = +inf.
  PlanStatus status = PlanStatus::kOk;
  float total = 0.0f;               // +inf when infeasible or bad input
  float transition_term = 0.0f;     // (1 - beta) / m * sum [...]
  float time_to_reach_term = 0.0f;  // beta (gamma TTR^2 + phi(x_TTR)), or the min-time cost
  float unknown_speed_term = 0.0f;  // alpha * mean speed in unknown space
  int transitions = 0;              // m
  float time_to_reach_s = 0.0f;     // TTR
  bool reaches_goal = false;
  std::uint32_t violations = 0;  // RolloutViolation bits
  [[nodiscard]] bool feasible() const noexcept {
    return status == PlanStatus::kOk && violations == 0;
  }
};

}  // namespace ramp::core
