// The simulated Velodyne, read back by the robot's own driver and decoder
// (hal::LidarDriver over the in-process packet source): real 1206-byte
// packets, ranges and azimuths where the world is, per-laser firing times
// that distort a moving scan exactly as the motion predicts.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "app/sim/lidar_sim.hpp"
#include "app/sim/raycast.hpp"
#include "app/sim/sim_packet_source.hpp"
#include "ramp/hal/lidar/lidar_driver.hpp"
#include "sim_fixture.hpp"

namespace ramp::sim {
namespace {

struct Collect final : hal::LidarConsumer {
  std::vector<std::vector<core::LidarPoint>> scans;
  std::vector<double> starts_s;
  void on_scan(const core::ScanSlice& s, const hal::ScanInfo& info) noexcept override {
    if (!info.complete) return;
    scans.emplace_back(s.points, s.points + s.count);
    starts_s.push_back(s.scan_start_s);
  }
};

struct Bench {
  Scenario scenario = test::flat_ground();
  World world;
  std::vector<std::vector<std::uint8_t>> raw;  // every packet, for the wire checks
  Collect out;

  // Sensor at (x0 + v t, 0, 0.85) looking along +x for duration_s.
  double wall_y_m = 0.0, wall_half_y_m = 20.0;

  void run(SimLidarModel model, double x0_m, double v_mps, double duration_s) {
    scenario.lidar.model = model;
    scenario.lidar.range_noise_m = 0.0;
    world = build_world(scenario, 1);
    Obstacle wall;  // a wall across the +x direction, 10 m ahead
    wall.shape = ObstacleShape::kBox;
    wall.structure = true;
    wall.center_m = {x0_m + 10.5, wall_y_m, 2.0};
    wall.half_m = {0.5, wall_half_y_m, 2.0};
    world.obstacles.push_back(wall);
    const RayCaster caster(world);
    LidarSim lidar(scenario.lidar, caster, 1);
    hal::LidarParams p;
    p.model = model == SimLidarModel::kVlp32c ? hal::LidarModel::kVlp32c : hal::LidarModel::kVlp16;
    p.allowed_sources = {"127.0.0.1"};
    std::atomic<bool> drained{false};
    auto source =
        std::make_unique<SimPacketSource>(static_cast<std::uint16_t>(p.data_port), drained);
    SimPacketSource* wire = source.get();
    hal::LidarDriver driver(p, std::move(source));
    struct Tap final : PacketSink {
      SimPacketSource* next;
      std::vector<std::vector<std::uint8_t>>* raw;
      void on_packet(std::span<const std::uint8_t> b, double t) noexcept override {
        raw->emplace_back(b.begin(), b.end());
        next->on_packet(b, t);
      }
    } tap;
    tap.next = wire;
    tap.raw = &raw;
    const auto pose = [&](double t) {
      return TimedPose{t, Eigen::Vector3d(x0_m + v_mps * t, 0.0, 0.85),
                       Eigen::Quaterniond::Identity()};
    };
    for (int ms = 0; ms < static_cast<int>(duration_s * 1000); ++ms) {
      lidar.advance(pose(ms * 1e-3), pose((ms + 1) * 1e-3), tap);
      drained = false;
      while (!drained) (void)driver.poll(out, 64);
    }
  }
};

TEST(SimLidar, EmitsRealVelodynePackets) {
  Bench b;
  b.run(SimLidarModel::kVlp16, 0.0, 0.0, 0.25);
  ASSERT_GT(b.raw.size(), 150u);  // 754 packets/s
  for (const auto& pkt : b.raw) {
    ASSERT_EQ(pkt.size(), 1206u);
    EXPECT_EQ(pkt[0], 0xFF);
    EXPECT_EQ(pkt[1], 0xEE);
    EXPECT_EQ(pkt[1204], 0x37);  // strongest return
    EXPECT_EQ(pkt[1205], 0x22);  // VLP-16
  }
  // Consecutive blocks advance by the rotation: 0.3981 deg per VLP-16 block at 10 Hz.
  const auto az = [&](std::size_t p, int blk) {
    return b.raw[p][blk * 100 + 2] | (b.raw[p][blk * 100 + 3] << 8);
  };
  EXPECT_NEAR(az(10, 1) - az(10, 0), 39.8, 1.0);
}

TEST(SimLidar, DecodedRangesLieOnTheWorld) {
  Bench b;
  b.run(SimLidarModel::kVlp16, 0.0, 0.0, 0.25);
  ASSERT_GE(b.out.scans.size(), 1u);
  const auto& scan = b.out.scans.front();
  EXPECT_GT(scan.size(), 14000u);  // about half the 28,900 beams hit the ground or the wall
  int ground = 0, wall = 0;
  for (const auto& p : scan) {
    // Sensor frame: the ground is 0.85 m below; the wall's face is at x = 10.
    const bool on_ground = std::abs(p.z_m + 0.85f) < 0.01f;
    const bool on_wall = std::abs(p.x_m - 10.0f) < 0.01f;
    ASSERT_TRUE(on_ground || on_wall) << p.x_m << " " << p.y_m << " " << p.z_m;
    ground += on_ground;
    wall += on_wall;
  }
  EXPECT_GT(ground, 1000);
  EXPECT_GT(wall, 1000);
}

TEST(SimLidar, LowestBeamRangeAndAzimuthCoverage) {
  Bench b;
  b.run(SimLidarModel::kVlp16, 0.0, 0.0, 0.25);
  const auto& scan = b.out.scans.front();
  const double expected_m = 0.85 / std::sin(15.0 * std::numbers::pi / 180.0);  // -15 deg laser
  int lowest = 0;
  bool quadrant[4] = {};
  for (const auto& p : scan) {
    if (p.ring != 0) continue;
    ++lowest;
    EXPECT_NEAR(std::sqrt(p.x_m * p.x_m + p.y_m * p.y_m + p.z_m * p.z_m), expected_m, 0.003);
    const double a = std::atan2(p.y_m, p.x_m);
    quadrant[static_cast<int>((a + std::numbers::pi) / (std::numbers::pi / 2)) % 4] = true;
  }
  EXPECT_NEAR(lowest, 1808, 10);  // one return a firing: 0.1 s / 55.296 us
  EXPECT_TRUE(quadrant[0] && quadrant[1] && quadrant[2] && quadrant[3]);
}

TEST(SimLidar, MotionDistortsTheScanByThePointTimes) {
  Bench b;
  constexpr double kSpeed_mps = 5.0;
  b.run(SimLidarModel::kVlp16, 0.0, kSpeed_mps, 0.25);
  ASSERT_GE(b.out.scans.size(), 1u);
  const auto& scan = b.out.scans.front();
  const double start = b.out.starts_s.front();
  double min_x = 1e9, max_x = -1e9;
  for (const auto& p : scan) {
    if (std::abs(p.z_m + 0.85f) < 0.05f || p.x_m < 5.0f) continue;  // wall points only
    min_x = std::min<double>(min_x, p.x_m);
    max_x = std::max<double>(max_x, p.x_m);
    // Where the sensor was when this laser fired, from the decoded time: the
    // receive stamp is the packet's end, so the times run up to one packet late.
    const double sensor_x = kSpeed_mps * (start + p.time_s);
    EXPECT_NEAR(sensor_x + p.x_m, 10.0, 0.01 + kSpeed_mps * 1.33e-3);
  }
  EXPECT_GT(max_x - min_x, 0.3);  // the wall is not where a static scan would put it
}

TEST(SimLidar, LeftIsLeft) {
  // A wall only on the left (+y, REP-103): a mirrored azimuth would put it right.
  Bench b;
  b.wall_y_m = 5.0;
  b.wall_half_y_m = 3.0;
  b.run(SimLidarModel::kVlp16, 0.0, 0.0, 0.25);
  int wall = 0;
  for (const auto& p : b.out.scans.front()) {
    if (std::abs(p.x_m - 10.0f) > 0.01f || p.z_m < -0.5f) continue;
    ++wall;
    EXPECT_GT(p.y_m, 1.9f);
    EXPECT_LT(p.y_m, 8.1f);
  }
  EXPECT_GT(wall, 100);
}

TEST(SimLidar, Vlp32cPacketsDecode) {
  Bench b;
  b.run(SimLidarModel::kVlp32c, 0.0, 0.0, 0.25);
  EXPECT_EQ(b.raw.front()[1205], 0x28);
  ASSERT_GE(b.out.scans.size(), 1u);
  int ground = 0;
  for (const auto& p : b.out.scans.front()) {
    const bool on_ground = std::abs(p.z_m + 0.85f) < 0.012f;
    ASSERT_TRUE(on_ground || std::abs(p.x_m - 10.0f) < 0.012f) << p.x_m << " " << p.z_m;
    ground += on_ground;
  }
  EXPECT_GT(ground, 5000);
}

TEST(SimLidar, GridWalkMatchesBruteForceOnTheHill) {
  Scenario s = test::shipped("hill30");
  s.terrain.width_m = 10.0;
  const World w = build_world(s, 1);
  const RayCaster caster(w);
  const Heightfield& g = w.ground;
  SplitMix64 rng(3);
  int hits = 0;
  for (int i = 0; i < 60; ++i) {
    const Eigen::Vector3d o(rng.uniform(-5, 40), rng.uniform(-4, 4), rng.uniform(7, 9));
    const double yaw = rng.uniform(-0.5, 0.5) + (i % 2) * std::numbers::pi;  // along the strip
    const double el = rng.uniform(-0.8, 0.05);
    const Eigen::Vector3d d(std::cos(el) * std::cos(yaw), std::cos(el) * std::sin(yaw),
                            std::sin(el));
    double best = -1.0;
    for (int r = 0; r + 1 < g.rows; ++r) {
      for (int c = 0; c + 1 < g.cols; ++c) {
        const double x0 = g.x0_m + c * g.resolution_m, y0 = g.y0_m + r * g.resolution_m;
        const Eigen::Vector3d p00(x0, y0, g.at(c, r)), p10(x0 + g.resolution_m, y0, g.at(c + 1, r));
        const Eigen::Vector3d p01(x0, y0 + g.resolution_m, g.at(c, r + 1));
        const Eigen::Vector3d p11(x0 + g.resolution_m, y0 + g.resolution_m, g.at(c + 1, r + 1));
        for (const double t :
             {ray_triangle(o, d, p00, p10, p11), ray_triangle(o, d, p00, p11, p01)}) {
          if (t >= 0.0 && t <= 100.0 && (best < 0.0 || t < best)) best = t;
        }
      }
    }
    const double walk = caster.cast_ground(o, d, 100.0);
    hits += best >= 0.0;
    if (best < 0.0) {
      EXPECT_LT(walk, 0.0);
    } else {
      EXPECT_NEAR(walk, best, 1e-9);
    }
  }
  EXPECT_GT(hits, 30);
}

}  // namespace
}  // namespace ramp::sim
