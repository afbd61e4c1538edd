// Fuzzes what a DDS peer controls: the fields of nav_msgs/Odometry,
// geometry_msgs/PoseStamped goals and cancellations, through the decoders,
// the checks, the input gate and the pose history, as the input thread runs
// them. Input: a sequence of records, each a kind byte then the raw fields
// (doubles, a stamp, then NUL-terminated frame ids); whatever is short is
// zero. Invariants: nothing crashes, the history only ever holds finite,
// increasing samples, and a goal in the mailbox is finite.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "app/dds/ros_convert.hpp"
#include "app/runtime/input_gate.hpp"
#include "gate_rig.hpp"

namespace {

using namespace ramp::app;

struct Reader {
  const std::uint8_t* p;
  std::size_t n;
  template <class T>
  T take() {
    T v{};
    const std::size_t k = n < sizeof(T) ? n : sizeof(T);
    std::memcpy(&v, p, k);
    p += k;
    n -= k;
    return v;
  }
  std::string text() {
    std::size_t k = 0;
    while (k < n && k < 32 && p[k] != 0) ++k;
    std::string s(reinterpret_cast<const char*>(p), k);
    const std::size_t used = k < n ? k + 1 : k;
    p += used;
    n -= used;
    return s;
  }
};

void check_history(const PoseReader& h) {
  ramp::core::StampedPose out[64];
  std::size_t n = 0;
  (void)h.window(-INFINITY, INFINITY, out, n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!out[i].pose.translation_m.allFinite() || !std::isfinite(out[i].stamp_s)) std::abort();
    if (i > 0 && !(out[i].stamp_s > out[i - 1].stamp_s)) std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // A small transform tree: a gate is made per input, and the default one
  // (64 frames x 1000 samples) would spend the run zeroing its buffer.
  static const Settings settings = [] {
    Settings s = default_settings();
    s.tf.max_frames = 8;
    s.tf.edge_samples = 16;
    return s;
  }();
  GateRig rig(settings, 64);
  InputGate& gate = rig.gate;
  Reader r{data, size};
  for (int records = 0; r.n > 0 && records < 64; ++records) {
    const std::uint8_t kind = r.take<std::uint8_t>() % 3;
    if (kind == 0) {
      nav_msgs_msg_dds__Odometry_ m{};
      m.header.stamp.sec = r.take<std::int32_t>();
      m.header.stamp.nanosec = r.take<std::uint32_t>();
      double* fields[] = {&m.pose.pose.position.x,    &m.pose.pose.position.y,
                          &m.pose.pose.position.z,    &m.pose.pose.orientation.x,
                          &m.pose.pose.orientation.y, &m.pose.pose.orientation.z,
                          &m.pose.pose.orientation.w, &m.twist.twist.linear.x,
                          &m.twist.twist.linear.y,    &m.twist.twist.angular.z};
      for (double* f : fields) *f = r.take<double>();
      std::string frame = r.text(), child = r.text();
      m.header.frame_id = frame.data();
      m.child_frame_id = r.take<std::uint8_t>() % 4 == 0 ? nullptr : child.data();
      const double now_s = r.take<double>();
      (void)gate.on_odometry(dds::decode_odometry(m, records), now_s);
    } else if (kind == 1) {
      geometry_msgs_msg_dds__PoseStamped_ g{};
      g.pose.position.x = r.take<double>();
      g.pose.position.y = r.take<double>();
      std::string frame = r.text();
      g.header.frame_id = r.take<std::uint8_t>() % 4 == 0 ? nullptr : frame.data();
      (void)gate.on_goal(dds::decode_goal(g));
    } else {
      gate.on_cancel();
    }
  }
  check_history(rig.poses);
  if (rig.goal.try_take() && rig.goal.front().active &&
      !(std::isfinite(rig.goal.front().x_m) && std::isfinite(rig.goal.front().y_m))) {
    std::abort();
  }
  return 0;
}
