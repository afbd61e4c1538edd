// What an odometry sample or a goal must satisfy before the stack uses it,
// and the reason when it does not. Pure functions of plain values: the DDS
// adapter (app/dds), the simulator and the tests all call the same checks.
// Real-time safe: no allocation, noexcept.
#pragma once

#include <cstdint>
#include <string_view>

#include "app/config/runtime_params.hpp"
#include "app/runtime/pose_history.hpp"

namespace ramp::app {

enum class OdomVerdict : std::uint8_t {
  kAccepted = 0,
  kWrongFrame,   // header.frame_id / child_frame_id not the configured frames
  kNonFinite,    // NaN or inf anywhere in pose, twist or stamp
  kBadRotation,  // quaternion far from unit length
  kBackwards,    // stamp not after the newest accepted stamp
  kStale,        // older than max_age_s against the receiver's clock
  kFuture,       // later than the receiver's clock plus max_future_s
  kOtherWriter,  // not from the source writer (dds.odom_writer_policy first_writer)
  kCount,
};
constexpr const char* odom_verdict_name(OdomVerdict v) noexcept {
  switch (v) {
    case OdomVerdict::kAccepted:
      return "accepted";
    case OdomVerdict::kWrongFrame:
      return "wrong_frame";
    case OdomVerdict::kNonFinite:
      return "non_finite";
    case OdomVerdict::kBadRotation:
      return "bad_rotation";
    case OdomVerdict::kBackwards:
      return "backwards_time";
    case OdomVerdict::kStale:
      return "stale";
    case OdomVerdict::kFuture:
      return "future_stamp";
    case OdomVerdict::kOtherWriter:
      return "other_writer";
    case OdomVerdict::kCount:
      break;
  }
  return "?";
}

struct OdomRules {
  std::string_view frame_id = "odom";
  std::string_view child_frame_id = "base_link";
  double max_age_s = 0.0;     // 0: the stamp is not compared with the receiver's clock
  double max_future_s = 0.0;  // 0: a stamp ahead of the receiver's clock is not refused
};

// One decoded nav_msgs/Odometry (strings point into the received message).
struct OdomInput {
  std::string_view frame_id;
  std::string_view child_frame_id;
  OdomSample sample;
  std::uint64_t writer = 0;  // who wrote it (DDS publication handle); 0: not known
};

// newest_stamp_s: the newest accepted stamp (or -inf); now_s: the receiver's
// clock in the estimator's time base (CLOCK_REALTIME for a ROS 2 system).
[[nodiscard]] OdomVerdict check_odometry(const OdomInput& in, const OdomRules& rules,
                                         double newest_stamp_s, double now_s) noexcept;

enum class GoalVerdict : std::uint8_t {
  kAccepted = 0,
  kDisabled,    // dds.goals_enabled is false
  kWrongFrame,  // not in the odom frame
  kNonFinite,
  kTooFar,  // farther from the robot than dds.goal_max_distance_m
  // Not in the odom frame and no transform into it (tf.enabled; tf_buffer.hpp):
  kFrameUnknown,       // a frame /tf and /tf_static never named
  kFrameNotConnected,  // no chain of transforms to the odom frame
  kStampTooOld,        // older than the transforms kept (tf.history_s)
  kStampTooNew,        // newer than the newest transform (tf.future_tolerance_s)
  kCount,
};
constexpr const char* goal_verdict_name(GoalVerdict v) noexcept {
  switch (v) {
    case GoalVerdict::kAccepted:
      return "accepted";
    case GoalVerdict::kDisabled:
      return "goal input disabled";
    case GoalVerdict::kWrongFrame:
      return "wrong frame";
    case GoalVerdict::kNonFinite:
      return "non-finite";
    case GoalVerdict::kTooFar:
      return "too far (dds.goal_max_distance_m)";
    case GoalVerdict::kFrameUnknown:
      return "frame unknown to tf";
    case GoalVerdict::kFrameNotConnected:
      return "frame not connected to the odom frame by tf";
    case GoalVerdict::kStampTooOld:
      return "stamp older than the tf history (tf.history_s)";
    case GoalVerdict::kStampTooNew:
      return "stamp newer than the newest transform (tf.future_tolerance_s)";
    case GoalVerdict::kCount:
      break;
  }
  return "?";
}

struct GoalRules {
  bool enabled = true;
  std::string_view frame_id = "odom";
  double max_distance_m = 50.0;
};

struct GoalInput {
  std::string_view frame_id;
  double x_m = 0.0;
  double y_m = 0.0;
  double z_m = 0.0;      // only for a transform into the odom frame
  double stamp_s = 0.0;  // header stamp: the time of that transform (0: the latest)
};

// The rules as a robot config sets them: one place, so the simulator's SIL
// hands a goal over under the same checks as ramp's DDS goal input.
[[nodiscard]] GoalRules goal_rules(const DdsParams& dds, double map_size_m) noexcept;

// robot_x_m / robot_y_m: where the robot is now (the newest pose).
[[nodiscard]] GoalVerdict check_goal(const GoalInput& in, const GoalRules& rules, double robot_x_m,
                                     double robot_y_m) noexcept;

}  // namespace ramp::app
