// Fuzzes the control cycle with random sequences of inputs, wheel faults and
// clock steps. Input: 4-byte records, each one cycle: [what, a, b, c]:
//   what bits 0-2: the event before the cycle (a pose, a goal, a map, a
//   scan, a re-arm, measured wheel speeds, a drive phase, a cancel);
//   bit 3: a fresh scan and map this cycle; bits 4 and 5 both set: wheel faults c & 0x3f
//   reported this cycle (hal::WheelFault); a: the clock step in ms.
// Invariants, after every cycle: the command is finite and within
// vehicle.max_wheel_speed_mps; a cycle with a reported fault does not drive
// and does not speed the wheels up; after a latched fault the robot never
// drives again before a re-arm.
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "app/runtime/pose_provider.hpp"
#include "control_rig.hpp"

namespace {

using namespace ramp;
using namespace ramp::app;

struct Fixture {
  Settings settings;
  std::unique_ptr<core::Planner> planner;
  Fixture() {
    settings = default_settings();
    settings.planner.samples = 32;
    settings.planner.threads = 1;
    planner = std::make_unique<core::Planner>(settings.planner, settings.vehicle, settings.risk);
  }
};

double speed(double l, double r) { return std::max(std::abs(l), std::abs(r)); }

void check(bool ok) {
  if (!ok) std::abort();
}

// The event of one record, before its cycle.
void apply_event(ControlRig& rig, const std::uint8_t* r, std::int64_t now_ns, double& stamp_s) {
  const auto signed_unit = [](std::uint8_t v) { return (static_cast<int>(v) - 128) / 128.0; };
  switch (r[0] & 7) {
    case 0: {
      OdomSample s;
      stamp_s += 0.05;
      s.stamp_s = stamp_s;
      s.received_ns = now_ns;
      s.pose = planar_pose(signed_unit(r[1]) * 5.0, signed_unit(r[2]) * 5.0, signed_unit(r[3]));
      (void)rig.peer.poses.push(s);
      break;
    }
    case 1:
      rig.peer.goal.back() = {signed_unit(r[1]) * 19.0, signed_unit(r[2]) * 19.0, true};
      rig.peer.goal.publish();
      break;
    case 2:
      rig.peer.static_pose.store((r[1] & 1) != 0);
      break;
    case 3:
      rig.peer.map.back().clears = r[1] & 3;
      rig.peer.map.publish();
      break;
    case 4:
      rig.arm.request();
      break;
    case 5: {
      auto& d = rig.wheels.feedback_.drives;
      d[0].velocity_mps = signed_unit(r[1]) * 8.0;
      d[1].velocity_mps = signed_unit(r[2]) * 8.0;
      d[0].velocity_fresh = d[1].velocity_fresh = (r[3] & 1) != 0;
      break;
    }
    case 6:
      rig.wheels.phase_ = static_cast<hal::WheelPhase>(r[1] % 5);
      break;
    case 7:
      rig.peer.goal.back() = {0.0, 0.0, false};
      rig.peer.goal.publish();
      break;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Fixture f;
  f.planner->reset();
  ControlRig rig;
  rig.build(f.settings, *f.planner);
  const double limit_mps = f.settings.vehicle.max_wheel_speed_mps;
  std::int64_t now_ns = 1'000'000'000;
  double stamp_s = 0.0;
  bool latched = false;
  std::uint64_t arms = 0;
  for (std::size_t off = 0; off + 4 <= size && off < 4 * 400; off += 4) {
    const std::uint8_t* r = data + off;
    now_ns += (1 + r[1]) * 1'000'000LL;
    apply_event(rig, r, now_ns, stamp_s);
    if (r[0] & 8) {
      rig.peer.last_scan_ns.store(now_ns);
      rig.peer.map.publish();
    }
    const auto faults = static_cast<std::uint16_t>((r[0] & 0x30) == 0x30 ? (r[3] & 0x3f) : 0);
    rig.wheels.feedback_.faults = faults;
    const double before = speed(rig.wheels.last_left, rig.wheels.last_right);
    if (rig.arm.count() != arms) {
      arms = rig.arm.count();
      latched = false;  // re-armed: may drive once the causes are gone
    }
    rig.cycle(now_ns);
    const DriveState state = rig.task->status().state.load();
    const double after = speed(rig.wheels.last_left, rig.wheels.last_right);
    check(std::isfinite(rig.wheels.last_left) && std::isfinite(rig.wheels.last_right));
    check(after <= limit_mps + 1e-9);
    if (faults != 0) {
      check(state != DriveState::kDriving);
      check(after <= before + 1e-9);
    }
    if (latched) check(state != DriveState::kDriving);
    latched |=
        (faults & hal::kWheelFaultForeignMaster) != 0 || rig.task->status().fault_latched.load();
  }
  return 0;
}
