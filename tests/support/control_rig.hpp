// A ControlTask on fresh channels, the caller holding the other end of each
// (what the other threads would write and read), over FakeWheels and a free
// 40 m map: the control cycle's tests and its fuzzer.
#pragma once

#include <algorithm>
#include <memory>

#include "app/runtime/control_task.hpp"
#include "fake_wheels.hpp"

namespace ramp::app {

struct ControlRig {
  struct Peer {
    PoseWriter poses;
    rt::ValueWriter<bool> static_pose;
    rt::MailboxWriter<Goal> goal;
    rt::MailboxWriter<MapSnapshot> map;
    rt::ValueWriter<std::int64_t> last_scan_ns;
    rt::MailboxReader<ControlSnapshot> telemetry;
    rt::MailboxReader<RolloutSnapshot> rollouts;
    rt::ValueReader<std::uint64_t> map_clears;
  };
  Peer peer;
  FakeWheels wheels;
  ArmRequests arm;
  std::unique_ptr<ControlTask> task;

  // (Re)builds the task and its channels; wheels and arm stay.
  void build(const Settings& settings, core::Planner& planner, bool rollouts = false) {
    auto poses = make_pose_history(256);
    auto static_pose = rt::make_value<bool>(false);
    auto goal = rt::make_mailbox<Goal>();
    auto map = rt::make_mailbox<MapSnapshot>();
    auto scan_ns = rt::make_value<std::int64_t>(0);
    auto mismatch_ns = rt::make_value<std::int64_t>(0);
    auto arrivals = make_slice_arrivals();
    auto map_clears = rt::make_value<std::uint64_t>(0);
    auto telemetry = rt::make_mailbox<ControlSnapshot>();
    auto rollout_box =
        rollouts ? rt::make_mailbox<RolloutSnapshot>() : rt::MailboxEnds<RolloutSnapshot>{};
    map.writer.init([](core::TerrainMap& m) {
      m.resize(200, 200);
      m.origin_x_m = -20.0;
      m.origin_y_m = -20.0;
      m.resolution_m = 0.2;
      std::fill(m.state.begin(), m.state.end(), core::CellState::kFree);
      std::fill(m.slope_rad.begin(), m.slope_rad.end(), 0.0f);
      std::fill(m.ascent_yaw_rad.begin(), m.ascent_yaw_rad.end(), 0.0f);
      std::fill(m.elevation_m.begin(), m.elevation_m.end(), 0.0f);
    });
    task = std::make_unique<ControlTask>(
        settings,
        ControlPorts{.poses = std::move(poses.reader),
                     .static_pose = std::move(static_pose.reader),
                     .goal = std::move(goal.reader),
                     .map = std::move(map.reader),
                     .last_scan_ns = std::move(scan_ns.reader),
                     .clock_mismatch_ns = std::move(mismatch_ns.reader),
                     .arrivals = std::move(arrivals.reader),
                     .telemetry = std::move(telemetry.writer),
                     .rollouts = std::move(rollout_box.writer),
                     .map_clears = std::move(map_clears.writer),
                     .arm = &arm},
        planner, &wheels);
    peer = Peer{std::move(poses.writer),       std::move(static_pose.writer),
                std::move(goal.writer),        std::move(map.writer),
                std::move(scan_ns.writer),     std::move(telemetry.reader),
                std::move(rollout_box.reader), std::move(map_clears.reader)};
  }
  void cycle(std::int64_t now_ns) {
    rt::CycleInfo info;
    info.wake_ns = now_ns;
    info.deadline_ns = now_ns;
    task->on_cycle(info);
  }
};

}  // namespace ramp::app
