// Odometry jumps. REP-105's odom frame is continuous: between two samples the
// robot cannot have moved farther than its wheels carried it. A pose that
// did (a relocalising or reset estimator, a bad fusion step) means the odom
// frame itself moved, and the map, kept in odom, no longer lines up with the
// robot: the control cycle stops (controlled stop, "odometry jump") and holds
// until the pose stream has been consistent for watchdog.odom_jump_resume_s;
// then the map is cleared (its cells are in the frame before the jump, which
// the stack cannot tell from a wrong estimate) and rebuilt from new scans,
// as at start-up. Pure and real-time safe: noexcept, no allocation.
#pragma once

#include <cstdint>

#include "app/runtime/pose_history.hpp"

namespace ramp::app {

struct OdomJumpParams {
  double margin_m = 0.5;        // watchdog.odom_jump_m (0: no check)
  double resume_s = 0.5;        // watchdog.odom_jump_resume_s (0: never resume)
  double max_speed_mps = 5.0;   // vehicle.max_wheel_speed_mps: no wheel goes faster
  double max_accel_mps2 = 4.0;  // vehicle.max_wheel_accel_mps2: speed gained within a gap
};

// How one sample compares with the previous one taken.
enum class PoseStep : std::uint8_t {
  kFirst,       // nothing to compare with yet: the reference
  kConsistent,  // within what the speed allows
  kJump,        // farther: the odom frame jumped
  kNonFinite,   // NaN / inf stamp, position or twist: ignored, the reference kept
  kNotNewer,    // stamp not after the reference's (the same sample again, or out of order)
};

// The farthest the robot can have moved in dt_s starting at most speed_mps
// fast (accelerating at most max_accel_mps2, never above max_speed_mps),
// plus the margin for estimator noise.
[[nodiscard]] double odom_jump_allowance_m(double dt_s, double speed_mps,
                                           const OdomJumpParams& p) noexcept;

class OdomJumpMonitor {
 public:
  explicit OdomJumpMonitor(const OdomJumpParams& p) noexcept : p_(p) {}

  // The newest sample the caller took. speed_mps: the fastest the robot is
  // known to have been going (commanded and measured wheel speeds); the
  // twists of both samples count too (a replay has no wheels).
  PoseStep offer(const OdomSample& s, double speed_mps) noexcept;

  // A jump not cleared yet: the robot must stand.
  [[nodiscard]] bool holding() const noexcept { return holding_; }
  [[nodiscard]] std::uint64_t jumps() const noexcept { return jumps_; }
  // Holds released so far: the caller clears the map once for each.
  [[nodiscard]] std::uint64_t releases() const noexcept { return releases_; }
  // The last jump: distance beyond its allowance.
  [[nodiscard]] double last_excess_m() const noexcept { return last_excess_m_; }

 private:
  OdomJumpParams p_;
  OdomSample ref_;
  bool have_ref_ = false;
  bool holding_ = false;
  double consistent_since_s_ = 0.0;  // stamp of the first sample after the jump
  std::uint64_t jumps_ = 0;
  std::uint64_t releases_ = 0;
  double last_excess_m_ = 0.0;
};

// The recovery around the monitor: a jump holds the robot; each release asks
// the mapper for one map clear, and the robot stands until the map in use was
// built after the last clear asked for. The caller acts on a step's flags
// (count the jump; on a release hand the clear count to the mapper and reset
// the planner's warm start); standing() only reads.
class OdomJumpRecovery {
 public:
  explicit OdomJumpRecovery(const OdomJumpParams& p) noexcept : monitor_(p) {}

  struct Step {
    bool jumped = false;    // this sample jumped
    bool released = false;  // consistent again: clear the map (clears_asked() is the new count)
  };
  Step offer(const OdomSample& s, double speed_mps) noexcept;

  [[nodiscard]] std::uint64_t clears_asked() const noexcept { return clears_asked_; }
  // map_clears: the clears the map in use was built after (MapSnapshot::clears).
  [[nodiscard]] bool standing(bool have_map, std::uint64_t map_clears) const noexcept {
    return monitor_.holding() || (clears_asked_ > 0 && (!have_map || map_clears < clears_asked_));
  }

 private:
  OdomJumpMonitor monitor_;
  std::uint64_t clears_asked_ = 0;
};

}  // namespace ramp::app
