// What the mapper hands the control cycle: the terrain map plus where it came
// from (which slices it contains and when their last packets arrived), so the
// control cycle can time LiDAR packet -> wheel command end to end. A
// MapSnapshot is a core::TerrainMap, so the planner and every reader of the
// map take it as one.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>

#include "ramp/core/terrain_map.hpp"
#include "ramp/rt/channel.hpp"

namespace ramp::app {

struct MapSnapshot : core::TerrainMap {
  std::uint64_t newest_slice = 0;  // LidarInput slice number of the newest slice mapped (0: none)
  std::uint64_t clears = 0;        // ControlPorts::map_clears the map had applied
  // The data clock (the LiDAR's and odometry's: system time on a robot, the
  // capture's in a replay): the time of the newest point of the newest slice
  // mapped, the stamp the map and terrain are published with.
  double newest_stamp_s = 0.0;
};

// When each recent slice's last packet arrived, by slice number: written by
// the mapper before it publishes a map containing the slice, read by the
// control cycle after it took that map. A ring of relaxed atomics: an entry
// the mapper has overwritten since (the reader fell kSlots slices behind) is
// detected by its slice number and skipped.
class SliceArrivals {
 public:
  static constexpr std::size_t kSlots = 1024;

  // Mapper thread.
  void record(std::uint64_t slice, std::int64_t last_packet_ns) noexcept {
    Slot& s = slots_[slice % kSlots];
    s.ns.store(last_packet_ns, std::memory_order_relaxed);
    s.slice.store(slice, std::memory_order_release);
  }
  // Control thread: the arrival of `slice`, or -1 if it is no longer (or not) there.
  [[nodiscard]] std::int64_t arrival_ns(std::uint64_t slice) const noexcept {
    const Slot& s = slots_[slice % kSlots];
    if (s.slice.load(std::memory_order_acquire) != slice) return -1;
    const std::int64_t ns = s.ns.load(std::memory_order_relaxed);
    return s.slice.load(std::memory_order_acquire) == slice ? ns : -1;
  }

 private:
  struct Slot {
    std::atomic<std::uint64_t> slice{0};
    std::atomic<std::int64_t> ns{0};
  };
  std::array<Slot, kSlots> slots_{};
};

// The mapper's end of the arrivals and the control cycle's.
class ArrivalWriter : public rt::ChannelEnd<SliceArrivals> {
 public:
  using rt::ChannelEnd<SliceArrivals>::ChannelEnd;
  void record(std::uint64_t slice, std::int64_t last_packet_ns) const noexcept {
    state().record(slice, last_packet_ns);
  }
};
class ArrivalReader : public rt::ChannelEnd<SliceArrivals> {
 public:
  using rt::ChannelEnd<SliceArrivals>::ChannelEnd;
  [[nodiscard]] std::int64_t arrival_ns(std::uint64_t slice) const noexcept {
    return state().arrival_ns(slice);
  }
};

[[nodiscard]] inline rt::Ends<ArrivalWriter, ArrivalReader> make_slice_arrivals() {
  auto a = std::make_shared<SliceArrivals>();
  return {ArrivalWriter(a), ArrivalReader(a)};
}

}  // namespace ramp::app
