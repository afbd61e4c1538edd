#include "app/runtime/input_gate.hpp"

#include <cmath>

namespace ramp::app {

InputGate::InputGate(const Settings& settings, PoseWriter poses, rt::MailboxWriter<Goal> goal,
                     rt::ValueWriter<bool> static_pose, ArmRequests* arm)
    : odom_frame_id_(settings.dds.odom_frame_id),
      base_frame_id_(settings.dds.base_frame_id),
      odom_rules_{odom_frame_id_, base_frame_id_, settings.dds.odom_max_age_s,
                  settings.dds.odom_max_future_skew_s},
      first_writer_only_(settings.dds.odom_writer_policy == OdomWriterPolicy::kFirstWriter),
      source_silence_ns_(static_cast<std::int64_t>(settings.watchdog.pose_timeout_s * 1e9)),
      goal_rules_(goal_rules(settings.dds, settings.map.size_m)),
      tf_(settings.tf.enabled ? std::make_unique<TfBuffer>(settings.tf, counters_.tf) : nullptr),
      poses_(std::move(poses)),
      goal_out_(std::move(goal)),
      static_pose_(std::move(static_pose)),
      arm_(arm),
      newest_stamp_s_(-INFINITY) {
  goal_rules_.frame_id = odom_frame_id_;
}

void InputGate::preset_static_pose(const OdomSample& s) noexcept {
  static_ = true;
  static_pose_.store(true);
  if (poses_.push(s) == PushStatus::kOk) {
    newest_ = s;
    have_newest_ = true;
  }
}

void InputGate::preset_goal(const Goal& g) noexcept {
  goal_out_.back() = g;
  goal_out_.publish();
}

OdomVerdict InputGate::on_odometry(const OdomInput& in, double now_s) noexcept {
  // A static pose (replay, bench) was pushed with stamp 0; real odometry
  // replaces it, whatever clock its stamps use.
  const bool was_static = static_;
  OdomVerdict v =
      from_other_writer(in)
          ? OdomVerdict::kOtherWriter
          : check_odometry(in, odom_rules_, was_static ? -INFINITY : newest_stamp_s_, now_s);
  if (v == OdomVerdict::kAccepted && poses_.push(in.sample) != PushStatus::kOk) {
    v = OdomVerdict::kBackwards;  // the history's own order check (same rule)
  }
  ++counters_.odom[static_cast<std::size_t>(v)];
  if (v == OdomVerdict::kAccepted) {
    take_source(in);
    newest_stamp_s_ = in.sample.stamp_s;
    newest_ = in.sample;
    have_newest_ = true;
    if (was_static) {
      static_ = false;
      static_pose_.store(false);
    }
  }
  return v;
}

bool InputGate::from_other_writer(const OdomInput& in) const noexcept {
  if (!first_writer_only_ || source_ == 0 || in.writer == 0 || in.writer == source_) return false;
  return in.sample.received_ns - source_heard_ns_ <= source_silence_ns_;
}

void InputGate::take_source(const OdomInput& in) noexcept {
  if (in.writer != 0 && in.writer != source_) {
    if (source_ != 0) ++counters_.source_changes;
    source_ = in.writer;
  }
  source_heard_ns_ = in.sample.received_ns;
}

GoalVerdict InputGate::into_odom(GoalInput& in) noexcept {
  if (!tf_ || !goal_rules_.enabled || in.frame_id == goal_rules_.frame_id) {
    return GoalVerdict::kAccepted;  // check_goal judges the frame
  }
  if (!std::isfinite(in.stamp_s)) return GoalVerdict::kNonFinite;
  core::Pose3 odom_from_frame;
  switch (tf_->lookup(goal_rules_.frame_id, in.frame_id, in.stamp_s, odom_from_frame)) {
    case TfLookupStatus::kOk:
      break;
    case TfLookupStatus::kUnknownFrame:
      return GoalVerdict::kFrameUnknown;
    case TfLookupStatus::kNotConnected:
    case TfLookupStatus::kCount:
      return GoalVerdict::kFrameNotConnected;
    case TfLookupStatus::kTooOld:
      return GoalVerdict::kStampTooOld;
    case TfLookupStatus::kTooNew:
      return GoalVerdict::kStampTooNew;
  }
  const Eigen::Vector3d p = odom_from_frame.translation_m +
                            odom_from_frame.rotation * Eigen::Vector3d(in.x_m, in.y_m, in.z_m);
  in = GoalInput{goal_rules_.frame_id, p.x(), p.y(), p.z(), in.stamp_s};
  return GoalVerdict::kAccepted;
}

GoalVerdict InputGate::on_goal(const GoalInput& given) noexcept {
  const double x = have_newest_ ? newest_.pose.translation_m.x() : 0.0;
  const double y = have_newest_ ? newest_.pose.translation_m.y() : 0.0;
  GoalInput in = given;
  GoalVerdict v = into_odom(in);
  if (v == GoalVerdict::kAccepted) v = check_goal(in, goal_rules_, x, y);
  ++counters_.goal[static_cast<std::size_t>(v)];
  counters_.last_goal_verdict.store(v, std::memory_order_relaxed);
  if (v == GoalVerdict::kAccepted) {
    goal_out_.back() = Goal{in.x_m, in.y_m, true};
    goal_out_.publish();
  }
  return v;
}

TfInsertVerdict InputGate::on_transform(const TfInput& in, bool is_static) noexcept {
  if (!tf_) return TfInsertVerdict::kAccepted;  // no reader is made then
  return tf_->insert(in, is_static);
}

void InputGate::on_cancel() noexcept {
  ++counters_.cancels;
  goal_out_.back() = Goal{0.0, 0.0, false};
  goal_out_.publish();
}

void InputGate::on_arm() noexcept {
  ++counters_.arms;
  if (arm_ != nullptr) arm_->request();
}

}  // namespace ramp::app
