#include "app/sim/lidar_sim.hpp"

#include <cmath>
#include <cstring>
#include <numbers>

namespace ramp::sim {
namespace {

constexpr double kFiring_s = 55.296e-6;    // one firing sequence (VLP-16, VLP-32C manuals)
constexpr double kLaserStep_s = 2.304e-6;  // between lasers (pairs on the VLP-32C)
constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr std::uint8_t kGroundReflectivity = 30, kObstacleReflectivity = 100;

hal::LidarModel hal_model(SimLidarModel m) {
  return m == SimLidarModel::kVlp32c ? hal::LidarModel::kVlp32c : hal::LidarModel::kVlp16;
}

}  // namespace

TimedPose sensor_pose(double t_s, const Eigen::Vector3d& p, const Eigen::Quaterniond& q,
                      const SimLidarParams& m) {
  const Eigen::Quaterniond mount =
      Eigen::AngleAxisd(m.yaw_deg * kDegToRad, Eigen::Vector3d::UnitZ()) *
      Eigen::AngleAxisd(m.pitch_deg * kDegToRad, Eigen::Vector3d::UnitY()) *
      Eigen::AngleAxisd(m.roll_deg * kDegToRad, Eigen::Vector3d::UnitX());
  return {t_s, p + q * Eigen::Vector3d(m.x_m, m.y_m, m.z_m), (q * mount).normalized()};
}

LidarSim::LidarSim(const SimLidarParams& params, const RayCaster& caster, std::uint64_t seed)
    : caster_(caster), rng_(seed ^ 0x11DA2ull) {
  const hal::LidarModel model = hal_model(params.model);
  // The manufacturer's nominal table, the same one the robot's decoder uses
  // when no calibration file is given.
  const hal::VelodyneCalibration cal = hal::builtin_calibration(model);
  laser_count_ = static_cast<int>(cal.lasers.size());
  for (int i = 0; i < laser_count_; ++i) {
    const auto& c = cal.lasers[static_cast<std::size_t>(i)];
    lasers_[static_cast<std::size_t>(i)] = {std::cos(c.vert_correction_rad),
                                            std::sin(c.vert_correction_rad),
                                            c.rot_correction_rad,
                                            c.dist_correction_m,
                                            c.vert_offset_m,
                                            c.horiz_offset_m};
  }
  if (model == hal::LidarModel::kVlp32c) {
    firings_per_block_ = 1;
    paired_ = true;
    unit_m_ = 0.004;
    product_ = hal::velodyne::kProductVlp32c;
  }
  deg_per_s_ = 360.0 * params.rate_hz;
  max_range_m_ = params.max_range_m;
  noise_m_ = params.range_noise_m;
  packet_.return_mode = hal::velodyne::kReturnStrongest;
  packet_.product = product_;
}

void LidarSim::fire(std::uint64_t k, const TimedPose& a, const TimedPose& b) noexcept {
  const int per_packet = hal::velodyne::kBlocksPerPacket * firings_per_block_;
  const int in_packet = static_cast<int>(k % static_cast<std::uint64_t>(per_packet));
  const int block = in_packet / firings_per_block_, f = in_packet % firings_per_block_;
  const double t_fire = static_cast<double>(k) * kFiring_s;
  auto& blk = packet_.blocks[block];
  if (f == 0) {
    const double az_deg = std::fmod(t_fire * deg_per_s_, 360.0);
    blk.flag = hal::velodyne::kBlockFlag;
    blk.azimuth_cdeg =
        static_cast<std::uint16_t>(static_cast<int>(std::lround(az_deg * 100.0)) % 36000);
  }
  if (in_packet == 0) {
    // Microseconds past the top of the hour of the first firing; the
    // simulated clock starts at a top of the hour.
    packet_.top_of_hour_us = static_cast<std::uint32_t>(
        static_cast<std::uint64_t>(std::llround(t_fire * 1e6)) % 3600000000ull);
  }
  const double span = b.t_s - a.t_s;
  const int lasers_in_firing = firings_per_block_ == 2 ? 16 : 32;
  for (int l = 0; l < lasers_in_firing; ++l) {
    const int slot = paired_ ? l / 2 : l;
    const double t = t_fire + slot * kLaserStep_s;
    const double w = span > 0.0 ? std::clamp((t - a.t_s) / span, 0.0, 1.0) : 1.0;
    const Eigen::Vector3d pos = a.position_m + w * (b.position_m - a.position_m);
    const Eigen::Quaterniond rot = a.rotation.slerp(w, b.rotation);
    const Laser& L = lasers_[static_cast<std::size_t>(l)];
    // The head turns clockwise seen from above (azimuth 90 deg = -y).
    const double az = t * deg_per_s_ * kDegToRad - L.rot_rad;
    const double ca = std::cos(az), sa = std::sin(az);
    const Eigen::Vector3d dir_s(L.cos_v * ca, -L.cos_v * sa, L.sin_v);
    // The decoder's laser offsets, inverted: the beam starts off the axis.
    const Eigen::Vector3d off_s(L.horiz_off_m * sa - L.vert_off_m * L.sin_v * ca,
                                L.horiz_off_m * ca + L.vert_off_m * L.sin_v * sa,
                                L.vert_off_m * L.cos_v);
    const RayHit hit = caster_.cast(pos + rot * off_s, rot * dir_s, max_range_m_);
    auto& ch = blk.channels[f * 16 + l];
    ch = {0, 0};
    if (hit.range_m < 0.0) continue;
    const double d = hit.range_m + (noise_m_ > 0.0 ? noise_m_ * rng_.normal() : 0.0);
    const long units = std::lround((d - L.dist_corr_m) / unit_m_);
    if (units <= 0 || units > 65535) continue;
    ch.distance = static_cast<std::uint16_t>(units);
    ch.reflectivity = hit.obstacle ? kObstacleReflectivity : kGroundReflectivity;
  }
}

void LidarSim::advance(const TimedPose& a, const TimedPose& b, PacketSink& sink) noexcept {
  const int per_packet = hal::velodyne::kBlocksPerPacket * firings_per_block_;
  // Firing k's last laser fires within the firing period: the firing belongs
  // to this interval when it starts in (a, b].
  while (static_cast<double>(next_firing_) * kFiring_s <= b.t_s) {
    fire(next_firing_, a, b);
    ++next_firing_;
    if (next_firing_ % static_cast<std::uint64_t>(per_packet) == 0) {
      std::uint8_t bytes[hal::velodyne::kDataPacketBytes];
      std::memcpy(bytes, &packet_, sizeof bytes);
      ++packets_;
      sink.on_packet(bytes, static_cast<double>(next_firing_) * kFiring_s);
    }
  }
}

}  // namespace ramp::sim
