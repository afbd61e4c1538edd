// Where odometry and goals enter the stack, whatever carries them (DDS, the
// simulator, a test): each one is checked (input_checks.hpp), counted by
// verdict, and only then written to the pose history or the goal mailbox. A
// goal outside the odom frame is first transformed into it through the tree
// of transforms the gate keeps (tf_buffer.hpp, fed by on_transform).
//
// Threading: one input thread calls on_odometry / on_goal / on_cancel /
// on_transform (it is the single writer of the pose history, the goal mailbox
// and the tree once the stack runs); the counters are atomics any thread may
// read. Real-time safe.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include "app/config/settings.hpp"
#include "app/runtime/arm_requests.hpp"
#include "app/runtime/control_task.hpp"
#include "app/runtime/input_checks.hpp"
#include "app/runtime/pose_history.hpp"
#include "app/runtime/tf_buffer.hpp"
#include "ramp/rt/channel.hpp"
#include "ramp/rt/counter.hpp"

namespace ramp::app {

// Counters indexed by a verdict enum, as one visit() section.
template <std::size_t N>
struct VerdictCounters {
  const std::array<rt::Counter, N>& by;
  const char* (*name)(int);
  const char* unit;
  const char* meaning;
  template <class V>
  void visit(V& v) const {
    for (std::size_t i = 0; i < N; ++i) v.counter(name(static_cast<int>(i)), by[i], unit, meaning);
  }
};

// An input's section: counts by verdict, then one counter of its own.
template <std::size_t N>
struct InputSection {
  const VerdictCounters<N>& by_verdict;
  const char* name;
  const rt::Counter& counter;
  const char* unit;
  const char* meaning;
  template <class V>
  void visit(V& v) const {
    by_verdict.visit(v);
    v.counter(name, counter, unit, meaning);
  }
};

// The goal verdicts as counter names (dotted identifiers; goal_verdict_name
// is the text the status gives an operator).
constexpr const char* goal_verdict_counter(GoalVerdict v) noexcept {
  switch (v) {
    case GoalVerdict::kAccepted:
      return "accepted";
    case GoalVerdict::kDisabled:
      return "disabled";
    case GoalVerdict::kWrongFrame:
      return "wrong_frame";
    case GoalVerdict::kNonFinite:
      return "non_finite";
    case GoalVerdict::kTooFar:
      return "too_far";
    case GoalVerdict::kFrameUnknown:
      return "frame_unknown";
    case GoalVerdict::kFrameNotConnected:
      return "frame_not_connected";
    case GoalVerdict::kStampTooOld:
      return "stamp_too_old";
    case GoalVerdict::kStampTooNew:
      return "stamp_too_new";
    case GoalVerdict::kCount:
      break;
  }
  return "unknown";
}

// The re-arm input's section.
struct ArmSection {
  const rt::Counter& requests;
  template <class V>
  void visit(V& v) const {
    v.counter("requests", requests, "messages", "re-arm requests taken (ramp/arm)");
  }
};

struct InputCounters {
  static constexpr std::size_t kOdom = static_cast<std::size_t>(OdomVerdict::kCount);
  static constexpr std::size_t kGoal = static_cast<std::size_t>(GoalVerdict::kCount);
  std::array<rt::Counter, kOdom> odom{};
  std::array<rt::Counter, kGoal> goal{};
  rt::Counter source_changes;  // odometry source writers taken over from a silent one
  rt::Counter cancels;
  rt::Counter arms;  // re-arm requests passed on (ramp/arm)
  TfCounters tf;     // the transform tree's inserts and lookups
  std::atomic<GoalVerdict> last_goal_verdict{GoalVerdict::kAccepted};

  template <class V>
  void visit(V& v) const {
    const VerdictCounters<kOdom> o{
        odom, [](int i) { return odom_verdict_name(static_cast<OdomVerdict>(i)); }, "samples",
        "odometry samples by verdict"};
    const VerdictCounters<kGoal> g{
        goal, [](int i) { return goal_verdict_counter(static_cast<GoalVerdict>(i)); }, "goals",
        "goals by verdict"};
    v.section("odom", InputSection<kOdom>{o, "source_changes", source_changes, "writers",
                                          "odometry sources taken over from a silent one"});
    v.section("goal",
              InputSection<kGoal>{g, "cancels", cancels, "messages", "goal cancellations taken"});
    v.section("arm", ArmSection{arms});
    v.section("tf", tf);
  }
};

// Writes: the pose history, the static-pose flag, the goal mailbox (the
// gate is their only writer). Reads: nothing of the stack's.
class InputGate {
 public:
  // Configuration time.
  // `arm`: where re-arm requests go (null: ramp/arm is counted, not acted on).
  InputGate(const Settings& settings, PoseWriter poses, rt::MailboxWriter<Goal> goal,
            rt::ValueWriter<bool> static_pose, ArmRequests* arm = nullptr);
  InputGate(const InputGate&) = delete;
  InputGate& operator=(const InputGate&) = delete;

  // Configuration time (a parked robot, a bench): one sample at stamp 0 that
  // never ages, until real odometry replaces it.
  void preset_static_pose(const OdomSample& s) noexcept;
  // Configuration time: a goal given on the command line (taken as is).
  void preset_goal(const Goal& g) noexcept;

  // now_s: the receiver's clock in the estimator's time base (see
  // OdomRules); the sample's received_ns must be set by the caller. Under
  // dds.odom_writer_policy first_writer the writer of the first sample taken
  // is the source; another writer's samples are refused until the source has
  // been silent for watchdog.pose_timeout_s (the robot is stopping for stale
  // odometry by then): a restarted estimator takes over, a second one
  // alongside never interleaves.
  OdomVerdict on_odometry(const OdomInput& in, double now_s) noexcept;
  // A goal outside the odom frame is transformed into it first (tf.enabled).
  GoalVerdict on_goal(const GoalInput& in) noexcept;
  // One transform of /tf (is_static false) or /tf_static (true); counted.
  TfInsertVerdict on_transform(const TfInput& in, bool is_static) noexcept;
  void on_cancel() noexcept;
  // A re-arm after a latched wheel fault (drive_faults.hpp).
  void on_arm() noexcept;

  [[nodiscard]] const InputCounters& counters() const noexcept { return counters_; }

 private:
  [[nodiscard]] bool from_other_writer(const OdomInput& in) const noexcept;
  void take_source(const OdomInput& in) noexcept;
  [[nodiscard]] GoalVerdict into_odom(GoalInput& in) noexcept;

  // The frame names the rules below point into, the gate's own: a gate
  // outlives the settings it was made from (not movable, so they stay put).
  const std::string odom_frame_id_;
  const std::string base_frame_id_;
  OdomRules odom_rules_;
  const bool first_writer_only_;
  const std::int64_t source_silence_ns_;  // watchdog.pose_timeout_s
  std::uint64_t source_ = 0;              // writer of the newest sample taken (0: none yet)
  std::int64_t source_heard_ns_ = 0;      // received_ns of the newest sample taken
  GoalRules goal_rules_;
  std::unique_ptr<TfBuffer> tf_;  // null: tf.enabled false (goals only in the odom frame)
  PoseWriter poses_;
  rt::MailboxWriter<Goal> goal_out_;
  rt::ValueWriter<bool> static_pose_;
  ArmRequests* arm_;
  bool static_ = false;       // what static_pose_ holds (this is its only writer)
  bool have_newest_ = false;  // newest_ holds a sample taken
  OdomSample newest_;         // the newest sample pushed (goal distance check)
  double newest_stamp_s_;
  InputCounters counters_;
};

}  // namespace ramp::app
