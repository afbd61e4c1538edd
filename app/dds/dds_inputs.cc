#include "app/dds/dds_inputs.hpp"

#include <time.h>

#include "app/dds/ros_convert.hpp"
#include "geometry_msgs.h"
#include "nav_msgs.h"
#include "ramp/rt/monotonic_clock.hpp"
#include "std_msgs.h"
#include "tf2_msgs.h"

namespace ramp::app::dds {
namespace {

constexpr int kBatch = 16;
// tf2's listener depth: a static broadcaster's whole set, or 1 s of /tf at 100 Hz.
constexpr int kTfDepth = 100;

double realtime_now_s() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

// Takes every waiting sample of `reader` on loan and calls f(sample, info) on
// the valid ones.
template <class Msg, class F>
void take_all(dds_entity_t reader, rt::Counter& invalid, F&& f) noexcept {
  void* samples[kBatch] = {};
  dds_sample_info_t infos[kBatch];
  for (;;) {
    const dds_return_t n = dds_take(reader, samples, infos, kBatch, kBatch);
    if (n <= 0) {
      if (n < 0) ++invalid;
      return;
    }
    for (dds_return_t i = 0; i < n; ++i) {
      if (infos[i].valid_data) {
        f(*static_cast<const Msg*>(samples[i]), infos[i]);
      } else {
        ++invalid;
      }
    }
    (void)dds_return_loan(reader, samples, n);
    if (n < kBatch) return;
  }
}

}  // namespace

DdsInputs::DdsInputs(const Participant& p, const Settings& settings, InputGate& gate,
                     rt::Counter& invalid, InputTap* tap)
    : gate_(gate), tap_(tap), invalid_(invalid) {
  const int depth = settings.dds.qos_depth;
  // Best effort matches reliable and best-effort (sensor QoS) publishers alike;
  // odometry is a stream where only the newest samples matter.
  odom_ = make_reader(p, &nav_msgs_msg_dds__Odometry__desc, settings.dds.odom_topic,
                      {.reliable = false, .transient_local = false, .depth = depth});
  if (settings.dds.goals_enabled) {
    goal_ = make_reader(p, &geometry_msgs_msg_dds__PoseStamped__desc, settings.dds.goal_topic,
                        {.reliable = true, .transient_local = false, .depth = depth});
    cancel_ = make_reader(p, &std_msgs_msg_dds__Empty__desc, settings.dds.cancel_topic,
                          {.reliable = true, .transient_local = false, .depth = depth});
    arm_ = make_reader(p, &std_msgs_msg_dds__Empty__desc, settings.dds.arm_topic,
                       {.reliable = true, .transient_local = false, .depth = depth});
  }
  if (settings.dds.goals_enabled && settings.tf.enabled) {
    // /tf as tf2 reads it, best effort so that any publisher matches; /tf_static
    // transient local, so transforms published before ramp started arrive too.
    tf_ = make_reader(p, &tf2_msgs_msg_dds__TFMessage__desc, settings.tf.topic,
                      {.reliable = false, .transient_local = false, .depth = kTfDepth});
    tf_static_ = make_reader(p, &tf2_msgs_msg_dds__TFMessage__desc, settings.tf.static_topic,
                             {.reliable = true, .transient_local = true, .depth = kTfDepth});
  }
  waitset_ = dds_create_waitset(p.handle());
  if (waitset_ < 0) throw DdsError("waitset", waitset_);
  for (const Endpoint* e : {&odom_, &goal_, &cancel_, &arm_, &tf_, &tf_static_}) {
    if (e->entity <= 0) continue;
    (void)dds_set_status_mask(e->entity, DDS_DATA_AVAILABLE_STATUS);
    const dds_return_t rc = dds_waitset_attach(waitset_, e->entity, e->entity);
    if (rc < 0) throw DdsError("waitset attach", rc);
  }
}

DdsInputs::~DdsInputs() { stop(); }

void DdsInputs::start() {
  thread_ = std::thread([this] { run(); });
}

void DdsInputs::stop() noexcept {
  stop_.store(true, std::memory_order_release);
  if (waitset_ > 0) (void)dds_waitset_set_trigger(waitset_, true);
  if (thread_.joinable()) thread_.join();
}

void DdsInputs::run() noexcept {
  dds_attach_t fired[6];
  while (!stop_.load(std::memory_order_acquire)) {
    // The timeout only bounds how long a stop request can go unseen.
    const dds_return_t n = dds_waitset_wait(waitset_, fired, 6, DDS_MSECS(200));
    if (n < 0) ++invalid_;
    take_odometry();
    // Before the goals: a goal sent just after its transform finds it.
    take_transforms(tf_static_.entity, true);
    take_transforms(tf_.entity, false);
    take_goals();
    take_cancels();
    take_arms();
  }
}

void DdsInputs::take_odometry() noexcept {
  take_all<nav_msgs_msg_dds__Odometry_>(
      odom_.entity, invalid_, [this](const auto& m, const dds_sample_info_t& info) {
        OdomInput in = decode_odometry(m, rt::monotonic_now_ns());
        in.writer = info.publication_handle;  // the writer's instance handle, never 0
        if (gate_.on_odometry(in, realtime_now_s()) == OdomVerdict::kAccepted && tap_) {
          tap_->offer(RecordedInput::kOdometry, &m, in.sample.stamp_s);
        }
      });
}

void DdsInputs::take_goals() noexcept {
  if (goal_.entity <= 0) return;
  take_all<geometry_msgs_msg_dds__PoseStamped_>(
      goal_.entity, invalid_, [this](const auto& m, const dds_sample_info_t&) {
        if (gate_.on_goal(decode_goal(m)) == GoalVerdict::kAccepted && tap_) {
          tap_->offer(RecordedInput::kGoal, &m, to_seconds(m.header.stamp));
        }
      });
}

void DdsInputs::take_transforms(dds_entity_t reader, bool is_static) noexcept {
  if (reader <= 0) return;
  take_all<tf2_msgs_msg_dds__TFMessage_>(
      reader, invalid_, [this, is_static](const auto& m, const dds_sample_info_t&) {
        for (std::uint32_t i = 0; i < m.transforms._length; ++i) {
          (void)gate_.on_transform(decode_transform(m.transforms._buffer[i]), is_static);
        }
      });
}

void DdsInputs::take_cancels() noexcept {
  if (cancel_.entity <= 0) return;
  take_all<std_msgs_msg_dds__Empty_>(
      cancel_.entity, invalid_,
      [this](const auto&, const dds_sample_info_t&) { gate_.on_cancel(); });
}

void DdsInputs::take_arms() noexcept {
  if (arm_.entity <= 0) return;
  take_all<std_msgs_msg_dds__Empty_>(
      arm_.entity, invalid_, [this](const auto&, const dds_sample_info_t&) { gate_.on_arm(); });
}

}  // namespace ramp::app::dds
