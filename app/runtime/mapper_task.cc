#include "app/runtime/mapper_task.hpp"

#include <span>

#include "app/runtime/pose_provider.hpp"
#include "ramp/rt/monotonic_clock.hpp"

namespace ramp::app {
namespace {

void set(std::atomic<std::uint64_t>& a, std::uint64_t v) noexcept {
  a.store(v, std::memory_order_relaxed);
}

}  // namespace

MapperTask::MapperTask(const Settings& settings, SlicePool& pool,
                       rt::Mailbox<core::StampedPose>& base_pose,
                       rt::Mailbox<core::TerrainMap>& map_out)
    : map_(settings.map),
      pool_(pool),
      base_pose_(base_pose),
      map_out_(map_out),
      sensor_in_base_(extrinsics_pose(settings.lidar.extrinsics)) {
  map_out_.init([this](core::TerrainMap& m) { map_.prepare(m); });
}

void MapperTask::run(const std::atomic<bool>& stop) noexcept {
  while (!stop.load(std::memory_order_acquire)) {
    SliceBuffer* b = pool_.take();
    if (b == nullptr) {
      rt::sleep_until_ns(rt::monotonic_now_ns() + 1'000'000);
      continue;
    }
    process(*b);
    pool_.release(b);
  }
}

void MapperTask::process(const SliceBuffer& slice) noexcept {
  if (base_pose_.try_take()) {
    const core::StampedPose& base = base_pose_.front();
    core::StampedPose sensor{base.stamp_s, compose(base.pose, sensor_in_base_)};
    if (pose_count_ == 2) poses_[0] = poses_[1];
    poses_[pose_count_ == 2 ? 1 : pose_count_] = sensor;
    pose_count_ = pose_count_ == 2 ? 2 : pose_count_ + 1;
  }
  const std::int64_t t0 = rt::monotonic_now_ns();
  const auto status =
      map_.update(slice.slice(), std::span<const core::StampedPose>(poses_, pose_count_));
  counters_.updates.fetch_add(1, std::memory_order_relaxed);
  if (status != core::MapUpdateStatus::kOk) {
    counters_.updates_without_pose.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  core::TerrainMap& out = map_out_.back();
  if (map_.export_to(out)) {
    std::uint64_t free_cells = 0, occupied = 0;
    for (const auto s : out.state) {
      free_cells += s == core::CellState::kFree;
      occupied += s == core::CellState::kOccupied;
    }
    map_out_.publish();
    counters_.published.fetch_add(1, std::memory_order_relaxed);
    set(counters_.free_cells, free_cells);
    set(counters_.occupied_cells, occupied);
  }
  set(counters_.points_ground, map_.counters().points_ground);
  set(counters_.points_obstacle, map_.counters().points_obstacle);
  counters_.update_ns.record(rt::monotonic_now_ns() - t0);
}

}  // namespace ramp::app
