// How a trial ends, decided from the physics every step: collision with a
// rock or structure (with the speed at impact), tip-over (roll / pitch past
// the limit or the chassis on the ground), sliding (sideways, or backwards
// down the hill while driving forwards), stuck, timeout, goal reached.
#pragma once

#include <array>
#include <string_view>

#include "app/sim/scenario.hpp"
#include "app/sim/vehicle.hpp"
#include "app/sim/world.hpp"

namespace ramp::sim {

// kGoalRefused: the robot refused the trial's goal (its goal checks, the same
// in SIL and HIL), so it never drove; its own outcome, not "stuck".
// kInvalid: a HIL trial whose physics fell behind the wall clock past the
// bench's limits (hil_realtime.hpp): the bench's outcome, never the robot's.
enum class Outcome {
  kRunning,
  kGoal,
  kCollision,
  kTipOver,
  kSlide,
  kStuck,
  kTimeout,
  kGoalRefused,
  kInvalid
};
inline constexpr core::ChoiceNames<Outcome, 9> kOutcomeNames{
    {{"running", Outcome::kRunning},
     {"goal", Outcome::kGoal},
     {"collision", Outcome::kCollision},
     {"tip_over", Outcome::kTipOver},
     {"slide", Outcome::kSlide},
     {"stuck", Outcome::kStuck},
     {"timeout", Outcome::kTimeout},
     {"goal_refused", Outcome::kGoalRefused},
     {"invalid", Outcome::kInvalid}}};

struct OutcomeReport {
  Outcome outcome = Outcome::kRunning;
  double t_s = 0.0;               // when it was decided
  double impact_speed_mps = 0.0;  // collision: speed at the first contact
  bool hit_structure = false;     // collision: a structure, not a rock
  double max_roll_deg = 0.0, max_pitch_deg = 0.0;
  double min_rock_clearance_m = 1e9;  // base_link to the nearest rock surface (horizontal)
};

class OutcomeDetector {
 public:
  OutcomeDetector(const Scenario& scenario, const World& world);
  // Once per physics step. commanded_mps: mean of the side commands.
  Outcome update(const VehicleState& s, const ContactSummary& c, double commanded_mps) noexcept;
  [[nodiscard]] const OutcomeReport& report() const noexcept { return report_; }
  // The robot refused the goal (its status says so): the trial ends here.
  Outcome goal_refused(double t_s) noexcept { return finish(Outcome::kGoalRefused, t_s); }

 private:
  Outcome finish(Outcome o, double t_s) noexcept;

  OutcomeParams p_;
  GoalParams goal_;
  const World& world_;
  OutcomeReport report_;
  double slide_since_s_ = -1.0;
  double slipped_m_ = 0.0;
  double last_t_s_ = 0.0;
  static constexpr int kTrack = 64;  // position samples, one a second (stuck window)
  std::array<Eigen::Vector2d, kTrack> track_{};
  int track_count_ = 0;
  double next_track_s_ = 0.0;
};

}  // namespace ramp::sim
