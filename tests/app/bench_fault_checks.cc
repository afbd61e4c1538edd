// What the control cycle's safety checks cost: the whole cycle of a robot
// config (read the wheel port, take and judge the inputs, plan, write) beside
// the checks alone (the drive-fault monitor, the wheel side's state and the
// judgement), in the same run. The checks run every cycle whatever the
// inputs, so "the cycle without them" is the cycle minus their time.
//   bench_fault_checks [config.yaml]   (default: config/warthog.yaml)
#include <benchmark/benchmark.h>

#include <cstdint>
#include <memory>
#include <string>

#include "app/config/settings.hpp"
#include "app/runtime/drive_faults.hpp"
#include "app/runtime/drive_judge.hpp"
#include "app/runtime/pose_provider.hpp"
#include "control_rig.hpp"
#include "ramp/core/plan/planner.hpp"

namespace {

using ramp::app::Settings;

std::string g_config = RAMP_SOURCE_DIR "/config/warthog.yaml";
constexpr std::int64_t kPeriodNs = 50'000'000;  // 20 Hz

Settings bench_settings() { return ramp::app::load_settings_file(g_config); }

// A parked robot with a goal 15 m ahead on a free map, every input fresh at
// each cycle: the cycle plans and drives, as on a robot.
void BM_ControlCycle(benchmark::State& state) {
  const Settings s = bench_settings();
  ramp::core::Planner planner(s.planner, s.vehicle, s.risk);
  ramp::app::ControlRig rig;
  rig.build(s, planner);
  rig.peer.static_pose.store(true);
  ramp::app::OdomSample pose;
  pose.stamp_s = 1.0;
  pose.received_ns = kPeriodNs;
  pose.pose = ramp::app::planar_pose(0.0, 0.0, 0.0);
  (void)rig.peer.poses.push(pose);
  rig.peer.goal.back() = {15.0, 0.0};
  rig.peer.goal.publish();
  std::int64_t now_ns = kPeriodNs;
  for (auto _ : state) {
    now_ns += kPeriodNs;
    rig.peer.last_scan_ns.store(now_ns);
    rig.peer.map.publish();
    rig.cycle(now_ns);
  }
  if (rig.task->status().state.load() != ramp::app::DriveState::kDriving) {
    state.SkipWithError("the cycle did not drive: the figure would not be a planning cycle");
  }
  state.counters["samples"] = s.planner.samples;
}

// The checks alone, on the inputs of a driving cycle: the wheels follow the
// command, nothing is wrong, so every check runs to its end.
void BM_FaultChecks(benchmark::State& state) {
  const Settings s = bench_settings();
  ramp::app::DriveFaultMonitor monitor(ramp::app::DriveFaultParams::from(s));
  const ramp::app::JudgeLimits limits = ramp::app::JudgeLimits::from(s);
  ramp::hal::WheelFeedback fb;
  fb.phase = ramp::hal::WheelPhase::kOperational;
  for (auto& d : fb.drives) {
    d.velocity_fresh = true;
    d.velocity_mps = 1.0;
    d.heartbeat_fresh = true;
  }
  const ramp::app::WheelSpeeds commanded{1.0, 1.0};
  ramp::app::CycleInputs in;
  in.have_goal = true;
  in.have_pose = true;
  in.have_map = true;
  in.goal_distance_m = 15.0;
  std::int64_t now_ns = kPeriodNs;
  for (auto _ : state) {
    now_ns += kPeriodNs;
    fb.stamp_s = 1e-9 * static_cast<double>(now_ns);
    const ramp::app::DriveFaultVerdict v =
        monitor.observe(fb, ramp::hal::WheelPhase::kOperational, commanded, now_ns);
    in.wheels = ramp::app::wheel_drive_state(ramp::hal::WheelIo::kOk,
                                             ramp::hal::WheelPhase::kOperational, true, v.stop);
    in.pose_received_ns = now_ns;
    in.last_scan_ns = now_ns;
    in.map_taken_ns = now_ns;
    benchmark::DoNotOptimize(ramp::app::judge(in, limits, now_ns));
  }
}

}  // namespace

BENCHMARK(BM_ControlCycle)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FaultChecks)->Unit(benchmark::kNanosecond);

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (argc > 1) g_config = argv[1];
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
