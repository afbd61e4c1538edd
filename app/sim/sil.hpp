// Software in the loop: one trial of the robot's own pipeline against the
// simulated world, in lockstep on the simulated clock. The packets the
// simulated LiDAR emits go through the robot's LiDAR driver and LiDAR input
// (hal decoder, scan assembly, slice pool), the robot's MapperTask and
// ControlTask (the same objects `ramp run` threads drive), and the wheel
// commands to the simulated drives. Every 1 ms physics step: LiDAR firings,
// odometry (with noise and latency), the mapper on every completed slice,
// the 20 Hz control cycle on its grid point. Nothing reads a wall clock on
// the data path, so a scenario and a seed give the same trial, bit for bit.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "app/config/settings.hpp"
#include "app/runtime/input_checks.hpp"
#include "app/runtime/stop_reason.hpp"
#include "app/sim/outcome.hpp"
#include "app/sim/scenario.hpp"
#include "app/sim/vehicle.hpp"
#include "app/sim/world.hpp"
#include "ramp/core/plan/trajectory.hpp"
#include "ramp/core/terrain_map.hpp"

namespace ramp::sim {

struct TracePoint {
  double t_s = 0.0, x_m = 0.0, y_m = 0.0, speed_mps = 0.0;
  double yaw_deg = 0.0;  // the body's heading
  bool known = false;    // the robot's own map holds its cell as known free
  // What the robot said of itself on its last control cycle: its status and
  // how many of the planner's rollouts were feasible, so a trial that stood
  // still says why (every plan infeasible, no goal, a refused goal, ...).
  app::DriveState state = app::DriveState::kNoGoal;
  int feasible_samples = 0;
  std::array<int, core::kViolationKinds> violated_samples{};  // core::kViolationNames
};

struct TrialResult {
  std::string scenario, pipeline;
  std::uint64_t seed = 0;
  OutcomeReport report;
  // What the robot's goal checks said of the trial's goal (refused: the
  // outcome is kGoalRefused).
  app::GoalVerdict goal_verdict = app::GoalVerdict::kAccepted;
  double avg_speed_mps = 0.0, max_speed_mps = 0.0;
  double avg_known_mps = 0.0, avg_unknown_mps = 0.0;  // NaN when never there
  double plan_ms_median = 0.0, plan_ms_max = 0.0;     // wall time of a planning cycle
  double map_ms_median = 0.0, map_ms_max = 0.0;       // wall time of a map update
  double wall_s = 0.0;                                // the whole trial, wall clock
  std::vector<TracePoint> trace;                      // 10 Hz
  // What the robot said over the trial's last seconds when it did not reach
  // the goal: its most frequent status and, while it planned, how many
  // samples were feasible and which constraint most of them broke.
  std::string stand_reason;
  std::vector<Obstacle> obstacles;  // the trial's rocks and structures
};

// Robot settings as the bench runs them: the scenario's LiDAR model and
// mount, packets from the simulator's loopback source, the planner seeded
// from the trial. Configuration time.
app::Settings sil_settings(const app::Settings& robot, const Scenario& s, std::uint64_t seed);

// Heading of the body's x axis projected on the ground plane.
[[nodiscard]] double body_yaw_deg(const VehicleState& st);

// The stand reason over the trace's last window_s (empty for a goal).
[[nodiscard]] std::string stand_reason(const TrialResult& r, double window_s);

// Speeds over the trace: average, maximum, in known and unknown cells.
void summarise_trace(TrialResult& r);

// A look at the robot's map during a trial, at every trace point (10 Hz): the
// body's true state and the map the planner used last. It returns false to
// end the trial there (the report's outcome is then kRunning). Tests use it
// to check what a pipeline's map holds at a given place on the course.
using MapProbe = std::function<bool(const VehicleState& body, const core::TerrainMap& map_in_use)>;

// Runs one trial to its outcome (or until the probe says stop). Configuration
// errors throw; the loop does not.
TrialResult run_trial(const Scenario& scenario, const app::Settings& robot, std::uint64_t seed,
                      const std::string& pipeline_label, const std::string& base_dir = ".",
                      const MapProbe& probe = {});

}  // namespace ramp::sim
