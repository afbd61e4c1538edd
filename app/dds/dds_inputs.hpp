// The DDS input thread: takes nav_msgs/Odometry, geometry_msgs/PoseStamped
// goals, std_msgs/Empty cancellations and re-arms (ramp/arm), and the
// transforms of /tf and /tf_static (tf2_msgs/TFMessage) that goals outside
// the odom frame are transformed with, as they arrive (a waitset, no polling)
// and hands each to the stack's InputGate, which checks, counts and stores it. This thread is the
// gate's only caller; it is not a real-time thread (Cyclone deserialises, and may allocate, before
// we see a sample).
#pragma once

#include <atomic>
#include <thread>

#include "app/config/settings.hpp"
#include "app/dds/dds_entities.hpp"
#include "app/dds/input_tap.hpp"
#include "app/runtime/input_gate.hpp"
#include "ramp/rt/counter.hpp"

namespace ramp::app::dds {

class DdsInputs {
 public:
  // Configuration time: creates the readers (the goal, cancel and arm readers only
  // when dds.goals_enabled: a robot in a demo takes goals from no one; the tf
  // readers when goals are taken and tf.enabled).
  // `invalid`: this thread is its only writer (samples Cyclone delivered with
  // invalid_data, i.e. disposals, and take errors); anyone may read it live.
  // `tap`: where accepted samples go to be recorded (nullptr: no recording).
  DdsInputs(const Participant& participant, const Settings& settings, InputGate& gate,
            rt::Counter& invalid, InputTap* tap = nullptr);
  ~DdsInputs();
  DdsInputs(const DdsInputs&) = delete;
  DdsInputs& operator=(const DdsInputs&) = delete;

  void start();
  void stop() noexcept;

 private:
  void run() noexcept;
  void take_odometry() noexcept;
  void take_goals() noexcept;
  void take_cancels() noexcept;
  void take_arms() noexcept;
  void take_transforms(dds_entity_t reader, bool is_static) noexcept;

  InputGate& gate_;
  InputTap* tap_;
  Endpoint odom_, goal_, cancel_, arm_, tf_, tf_static_;
  dds_entity_t waitset_ = 0;
  std::atomic<bool> stop_{false};
  rt::Counter& invalid_;
  std::thread thread_;
};

}  // namespace ramp::app::dds
