// The mapper thread: takes slices as they arrive, updates the rolling map
// with the sensor poses over the slice, and publishes the planner's snapshot.
#pragma once

#include <atomic>
#include <cstdint>

#include "app/config/settings.hpp"
#include "app/runtime/slice_pool.hpp"
#include "ramp/core/map/rolling_terrain_map.hpp"
#include "ramp/rt/latency_histogram.hpp"
#include "ramp/rt/mailbox.hpp"

namespace ramp::app {

struct MapperCounters {
  std::atomic<std::uint64_t> updates{0};
  std::atomic<std::uint64_t> updates_without_pose{0};
  std::atomic<std::uint64_t> published{0};
  std::atomic<std::uint64_t> free_cells{0};  // of the last published map
  std::atomic<std::uint64_t> occupied_cells{0};
  std::atomic<std::uint64_t> points_ground{0};
  std::atomic<std::uint64_t> points_obstacle{0};
  rt::LatencyHistogram update_ns;
};

class MapperTask {
 public:
  // Configuration time: sizes the map and the three snapshot buffers.
  MapperTask(const Settings& settings, SlicePool& pool, rt::Mailbox<core::StampedPose>& base_pose,
             rt::Mailbox<core::TerrainMap>& map_out);

  // Thread body: until stop; idles 1 ms when no slice is waiting.
  void run(const std::atomic<bool>& stop) noexcept;
  // One slice (exposed for tests). Real-time safe.
  void process(const SliceBuffer& slice) noexcept;

  [[nodiscard]] const MapperCounters& counters() const noexcept { return counters_; }

 private:
  core::RollingTerrainMap map_;
  SlicePool& pool_;
  rt::Mailbox<core::StampedPose>& base_pose_;
  rt::Mailbox<core::TerrainMap>& map_out_;
  core::Pose3 sensor_in_base_;
  core::StampedPose poses_[2];  // the two newest sensor poses, oldest first
  int pose_count_ = 0;
  MapperCounters counters_;
};

}  // namespace ramp::app
