// Where odometry and goals enter the stack, whatever carries them (DDS, the
// simulator, a test): each one is checked (input_checks.hpp), counted by
// verdict, and only then written to the pose history or the goal mailbox.
//
// Threading: one input thread calls on_odometry / on_goal / on_cancel (it is
// the single writer of the pose history and the goal mailbox once the stack
// runs); the counters are atomics any thread may read. Real-time safe.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>

#include "app/config/settings.hpp"
#include "app/runtime/control_task.hpp"
#include "app/runtime/input_checks.hpp"
#include "app/runtime/pose_history.hpp"

namespace ramp::app {

struct InputCounters {
  std::array<std::atomic<std::uint64_t>, static_cast<int>(OdomVerdict::kCount)> odom{};
  std::array<std::atomic<std::uint64_t>, static_cast<int>(GoalVerdict::kCount)> goal{};
  std::atomic<std::uint64_t> cancels{0};
  std::atomic<GoalVerdict> last_goal_verdict{GoalVerdict::kAccepted};
  std::atomic<double> newest_odom_stamp_s{0.0};

  // Every counter once, with its unit and meaning (walked by the status line,
  // the DDS status and diagnostics): v.counter(name, value, unit, meaning).
  template <class V>
  void visit(V& v) const {
    for (int i = 0; i < static_cast<int>(OdomVerdict::kCount); ++i) {
      v.counter("odom", odom_verdict_name(static_cast<OdomVerdict>(i)), odom[i].load(), "samples",
                "odometry samples by verdict");
    }
    for (int i = 0; i < static_cast<int>(GoalVerdict::kCount); ++i) {
      v.counter("goal", goal_verdict_name(static_cast<GoalVerdict>(i)), goal[i].load(), "goals",
                "goals by verdict");
    }
    v.counter("goal", "cancels", cancels.load(), "messages", "goal cancellations taken");
  }
};

class InputGate {
 public:
  // Configuration time. All references outlive the gate.
  InputGate(const Settings& settings, PoseHistory& poses, rt::Mailbox<Goal>& goal_out,
            std::atomic<bool>& static_pose);

  // now_s: the receiver's clock in the estimator's time base (see
  // OdomRules); the sample's received_ns must be set by the caller.
  OdomVerdict on_odometry(const OdomInput& in, double now_s) noexcept;
  GoalVerdict on_goal(const GoalInput& in) noexcept;
  void on_cancel() noexcept;

  [[nodiscard]] const InputCounters& counters() const noexcept { return counters_; }

 private:
  OdomRules odom_rules_;
  GoalRules goal_rules_;
  PoseHistory& poses_;
  rt::Mailbox<Goal>& goal_out_;
  std::atomic<bool>& static_pose_;
  double newest_stamp_s_;
  InputCounters counters_;
};

}  // namespace ramp::app
