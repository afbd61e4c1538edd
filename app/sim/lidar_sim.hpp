// The simulated Velodyne (VLP-16 or VLP-32C): every laser fires at its own
// time from the manual's firing table, along the azimuth the head has then
// and from the sensor pose at that instant, so motion distorts the scan as
// on a robot. Returns are packed into real 1206-byte data packets (block
// azimuths, 2 mm / 4 mm distances, top-of-hour timestamp, return mode and
// product byte) and handed to a PacketSink when a packet is complete.
// Single-threaded; allocation-free after construction.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <span>

#include "app/sim/raycast.hpp"
#include "app/sim/scenario.hpp"
#include "app/sim/world.hpp"
#include "ramp/hal/lidar/velodyne_calibration.hpp"
#include "ramp/hal/lidar/velodyne_wire.hpp"

namespace ramp::sim {

class PacketSink {
 public:
  virtual ~PacketSink() = default;
  // stamp_s: when the packet is complete (what a receiver would stamp).
  virtual void on_packet(std::span<const std::uint8_t> bytes, double stamp_s) noexcept = 0;
};

// Sensor (not base_link) in the world at a time.
struct TimedPose {
  double t_s = 0.0;
  Eigen::Vector3d position_m{0, 0, 0};
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
};

class LidarSim {
 public:
  LidarSim(const SimLidarParams& params, const RayCaster& caster, std::uint64_t seed);
  // Fires every laser whose time falls in (a.t_s, b.t_s], the pose linearly
  // interpolated between a and b; complete packets go to sink.
  void advance(const TimedPose& a, const TimedPose& b, PacketSink& sink) noexcept;

  [[nodiscard]] std::uint64_t packets() const noexcept { return packets_; }
  [[nodiscard]] std::uint8_t product() const noexcept { return product_; }

 private:
  void fire(std::uint64_t firing, const TimedPose& a, const TimedPose& b) noexcept;

  struct Laser {
    double cos_v, sin_v, rot_rad, dist_corr_m, vert_off_m, horiz_off_m;
  };
  std::array<Laser, 32> lasers_{};
  int laser_count_ = 16;
  int firings_per_block_ = 2;  // VLP-16: two sequences of 16 lasers per block
  bool paired_ = false;        // VLP-32C fires lasers 2k and 2k+1 together
  double unit_m_ = 0.002;
  std::uint8_t product_ = hal::velodyne::kProductVlp16;
  double deg_per_s_ = 3600.0;
  double max_range_m_ = 100.0;
  double noise_m_ = 0.0;
  const RayCaster& caster_;
  SplitMix64 rng_;
  std::uint64_t next_firing_ = 0;  // global firing index; firing k starts at k * period
  hal::velodyne::DataPacket packet_{};
  std::uint64_t packets_ = 0;
};

// World pose of the sensor: base_link pose composed with the mount.
TimedPose sensor_pose(double t_s, const Eigen::Vector3d& base_position_m,
                      const Eigen::Quaterniond& base_rotation, const SimLidarParams& mount);

}  // namespace ramp::sim
