// Velodyne decoders against the real captures and nebula's reference clouds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#include "capture_util.hpp"
#include "pcd_ref.hpp"
#include "ramp/hal/lidar/velodyne_decoder.hpp"
#include "ramp/hal/lidar/velodyne_wire.hpp"
#include "shared_data.hpp"

namespace ramp::hal {
namespace {

using test::shared_path;

LidarParams params(LidarModel m, double cut_deg, double min_m, double max_m) {
  LidarParams p;
  p.model = m;
  p.cut_angle_deg = cut_deg;
  p.min_range_m = min_m;
  p.max_range_m = max_m;
  return p;
}

double azimuth_deg(double x, double y) {  // Velodyne convention: clockwise from x
  double a = std::atan2(-y, x) * 180.0 / std::numbers::pi;
  return a < 0 ? a + 360.0 : a;
}

struct MatchStats {
  std::size_t ref = 0, ours = 0, matched = 0, range_z_ok = 0, az_ok = 0;
  double max_az_deg = 0;
};

// For each reference point: the point of ours on the same beam (elevation)
// with the nearest azimuth; then compare range, z and azimuth.
MatchStats match(const test::PcdCloud& ref, const std::vector<core::LidarPoint>& ours) {
  struct P {
    double az, r, z, el;
  };
  std::vector<P> o;
  for (const auto& p : ours) {
    const double r =
        std::sqrt(double(p.x_m) * p.x_m + double(p.y_m) * p.y_m + double(p.z_m) * p.z_m);
    o.push_back(
        {azimuth_deg(p.x_m, p.y_m), r, p.z_m, std::asin(p.z_m / r) * 180 / std::numbers::pi});
  }
  std::vector<std::size_t> idx(o.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  std::sort(idx.begin(), idx.end(), [&](auto a, auto b) { return o[a].az < o[b].az; });
  MatchStats s;
  s.ref = ref.points;
  s.ours = ours.size();
  for (std::size_t i = 0; i < ref.points; ++i) {
    const double x = ref.get(i, "x"), y = ref.get(i, "y"), z = ref.get(i, "z");
    const double r = std::sqrt(x * x + y * y + z * z), az = azimuth_deg(x, y);
    const double el = std::asin(z / r) * 180 / std::numbers::pi;
    double best = 1e9;
    std::size_t bi = 0;
    for (double shift : {0.0, 360.0, -360.0}) {
      auto lo = std::lower_bound(idx.begin(), idx.end(), az + shift - 0.3,
                                 [&](std::size_t a, double v) { return o[a].az < v; });
      for (auto it = lo; it != idx.end() && o[*it].az <= az + shift + 0.3; ++it) {
        const auto& q = o[*it];
        if (std::fabs(q.el - el) > 0.1) continue;
        const double cost = std::fabs(q.r - r) + 0.01 * std::fabs(q.az - az - shift);
        if (cost < best) {
          best = cost;
          bi = *it;
        }
      }
    }
    if (best > 1e8) continue;
    ++s.matched;
    const auto& q = o[bi];
    if (std::fabs(q.r - r) <= 1e-3 && std::fabs(q.z - z) <= 1e-3) ++s.range_z_ok;
    double daz = std::fabs(q.az - az);
    daz = std::min(daz, 360.0 - daz);
    if (daz <= 0.15) ++s.az_ok;
    s.max_az_deg = std::max(s.max_az_deg, daz);
  }
  return s;
}

// VLP-32C against nebula's first scan (cut 180 deg, 0.4-50 m, cloud window
// 270..90 deg on the firing azimuth, before rot_correction).
// Why azimuth differs by up to ~0.13 deg: nebula offsets laser i by
// 2.304 us x i within the 55.296 us firing sequence, while the manual (and
// this decoder) fires lasers 2k and 2k+1 together, 2.304 us x k. For the
// upper lasers that is up to 16 x 2.304 us = 37 us later in nebula, i.e. up
// to 37/55.3 of one block's azimuth step (~0.2 deg at 10 Hz, 0.13 deg
// measured here). Range and z do not depend on the azimuth, so they must
// agree to 1 mm; azimuth within 0.15 deg.
TEST(Velodyne, Vlp32cMatchesNebula) {
  RAMP_REQUIRE_SHARED("data/lidar/nebula_vlp32_from_db3.pcap");
  const auto calib =
      load_velodyne_calibration(shared_path("data/lidar/ref/calib/cal_nebula_VLP32.yaml"));
  std::vector<double> rot_deg_by_ring(32);
  for (const auto& l : calib.lasers)
    rot_deg_by_ring[l.ring] = l.rot_correction_rad * 180 / std::numbers::pi;
  VelodyneDecoder dec(params(LidarModel::kVlp32c, 180.0, 0.4, 50.0), calib);
  auto scans =
      test::decode_capture(shared_path("data/lidar/nebula_vlp32_from_db3.pcap"), dec, 2368);
  ASSERT_GE(scans.size(), 1u);
  std::vector<core::LidarPoint> window;
  for (const auto& p : scans[0].points) {
    double a = azimuth_deg(p.x_m, p.y_m) + rot_deg_by_ring[p.ring];  // back to the firing azimuth
    a = std::fmod(a + 360.0, 360.0);
    if (a >= 270.0 || a <= 90.0) window.push_back(p);
  }
  const auto ref =
      test::read_pcd(shared_path("data/lidar/ref/nebula/vlp32_1713492677464078412.pcd"));
  const auto s = match(ref, window);
  std::printf(
      "vlp32c: scans %zu, ref %zu ours %zu matched %zu range/z ok %zu az ok %zu max az %.3f\n",
      scans.size(), s.ref, s.ours, s.matched, s.range_z_ok, s.az_ok, s.max_az_deg);
  EXPECT_NEAR(double(s.ours), double(s.ref), 0.01 * s.ref);
  EXPECT_GE(s.range_z_ok, 0.98 * s.ref);
  EXPECT_GE(s.az_ok, 0.98 * s.ref);
  EXPECT_EQ(dec.counters().bad_block_flag, 0u);
  EXPECT_EQ(dec.counters().product_mismatch, 0u);
}

// VLP-16 dual return against nebula's scan (cut 0 deg, 0.3-300 m). The file
// name's stamp is the capture's last full turn; identical returns appear once
// (nebula's IDENTICAL type). The ~3% residual: nebula places some firings at
// packet edges at a different azimuth than the manual's interpolation (e.g.
// two consecutive firings of one laser at the same azimuth), so a few points
// pair up with a neighbouring firing whose range differs by a few mm.
TEST(Velodyne, Vlp16DualMatchesNebula) {
  RAMP_REQUIRE_SHARED("data/lidar/nebula_vlp16_from_db3.pcap");
  VelodyneDecoder dec(
      params(LidarModel::kVlp16, 0.0, 0.3, 300.0),
      load_velodyne_calibration(shared_path("data/lidar/ref/calib/cal_nebula_VLP16.yaml")));
  auto scans =
      test::decode_capture(shared_path("data/lidar/nebula_vlp16_from_db3.pcap"), dec, 2368);
  ASSERT_EQ(scans.size(), 4u);
  EXPECT_EQ(dec.return_mode(), velodyne::kReturnDual);
  const auto ref =
      test::read_pcd(shared_path("data/lidar/ref/nebula/vlp16_1673400472138016708.pcd"));
  const auto& scan = scans.back();
  const auto s = match(ref, scan.points);
  std::printf("vlp16: ref %zu ours %zu matched %zu range/z ok %zu az ok %zu\n", s.ref, s.ours,
              s.matched, s.range_z_ok, s.az_ok);
  EXPECT_NEAR(double(s.ours), double(s.ref), 0.01 * s.ref);
  EXPECT_GE(s.range_z_ok, 0.97 * s.ref);
  // nebula: 14,455 IDENTICAL points and 376 points of distinct last/strongest pairs.
  std::size_t second = 0;
  for (const auto& p : scan.points) second += p.return_index;
  EXPECT_GT(second, 150u);
  EXPECT_LT(second,
            400u);  // more than nebula: ours also counts lasts whose strongest is 0 / out of range
  EXPECT_TRUE(scan.info.complete);
  // Points come in firing order: time never goes back inside a scan, and a
  // scan closed mid-packet keeps its own first points (regression: the rest
  // of that packet once overwrote them).
  for (const auto& sc : scans) {
    ASSERT_FALSE(sc.points.empty());
    EXPECT_LT(sc.points.front().time_s, 1e-4f);  // the scan's first firing
    for (std::size_t i = 1; i < sc.points.size(); ++i) {
      ASSERT_GE(sc.points[i].time_s, sc.points[i - 1].time_s) << "point " << i;
    }
  }
  for (const auto& p : scan.points) {
    ASSERT_GE(p.time_s, 0.0f);
    ASSERT_LT(p.time_s, 0.2f);
    ASSERT_LT(p.ring, 16);
  }
}

TEST(Velodyne, MrptHdl32eThreeScans) {
  RAMP_REQUIRE_SHARED("data/lidar/mrpt_sample_velodyne_hdl32.pcap");
  VelodyneDecoder dec(params(LidarModel::kHdl32e, 0.0, 0.5, 120.0),
                      builtin_calibration(LidarModel::kHdl32e));
  auto scans =
      test::decode_capture(shared_path("data/lidar/mrpt_sample_velodyne_hdl32.pcap"), dec, 2368);
  EXPECT_EQ(scans.size(), 3u);
  EXPECT_EQ(dec.counters().decoded, 500u);
  std::size_t complete = 0;
  for (const auto& s : scans) complete += s.info.complete;
  EXPECT_EQ(complete, 2u);  // the first is the partial turn before the first wrap
}

TEST(Velodyne, MrptVlp16FourScansAndGps) {
  RAMP_REQUIRE_SHARED("data/lidar/mrpt_sample_velodyne_vlp16_gps.pcap");
  VelodyneDecoder dec(params(LidarModel::kVlp16, 0.0, 0.5, 120.0),
                      builtin_calibration(LidarModel::kVlp16));
  auto scans = test::decode_capture(shared_path("data/lidar/mrpt_sample_velodyne_vlp16_gps.pcap"),
                                    dec, 2368);
  EXPECT_EQ(scans.size(), 4u);
  PcapReader reader(shared_path("data/lidar/mrpt_sample_velodyne_vlp16_gps.pcap").string());
  Datagram d;
  int gprmc = 0, positions = 0;
  while (reader.next(d) == PcapReader::Next::kDatagram) {
    if (d.dst_port != 8308) continue;
    VelodynePosition pos;
    ASSERT_TRUE(dec.decode_position(d.payload, d.size, pos));
    ++positions;
    if (std::strncmp(pos.nmea, "$GPRMC", 6) == 0) ++gprmc;
  }
  EXPECT_EQ(positions, 57);
  EXPECT_EQ(gprmc, 57);
}

TEST(Velodyne, GadomskiSinglePacketValues) {
  RAMP_REQUIRE_SHARED("data/lidar/extra/gadomski_single.pcap");
  PcapReader reader(shared_path("data/lidar/extra/gadomski_single.pcap").string());
  Datagram d;
  ASSERT_EQ(reader.next(d), PcapReader::Next::kDatagram);
  ASSERT_EQ(d.size, velodyne::kDataPacketBytes);
  velodyne::DataPacket pkt;
  std::memcpy(&pkt, d.payload, sizeof pkt);
  EXPECT_EQ(pkt.blocks[0].azimuth_cdeg, 22970);
  EXPECT_EQ(pkt.blocks[11].azimuth_cdeg, 23408);
  EXPECT_NEAR(pkt.blocks[0].channels[0].distance * 0.002, 6.524, 1e-9);
  EXPECT_EQ(pkt.blocks[0].channels[0].reflectivity, 4);
  // The decoder's first point is block 0, laser 0 (-15 deg) at 229.70 deg.
  auto p = params(LidarModel::kVlp16, 0.0, 0.1, 200.0);
  VelodyneDecoder dec(p, builtin_calibration(LidarModel::kVlp16));
  ASSERT_EQ(dec.decode(d.payload, d.size, d.stamp_s), DecodeStatus::kOk);
  const core::LidarPoint& q = dec.assembler().open_data()[0];
  const double r = std::sqrt(q.x_m * q.x_m + q.y_m * q.y_m + q.z_m * q.z_m);
  EXPECT_NEAR(r, 6.524, 1e-4);
  EXPECT_NEAR(azimuth_deg(q.x_m, q.y_m), 229.70, 0.01);
  EXPECT_NEAR(std::asin(q.z_m / r) * 180 / std::numbers::pi, -15.0, 1e-3);
  EXPECT_EQ(q.ring, 0);
  EXPECT_FLOAT_EQ(q.intensity, 4.0f);
  EXPECT_FLOAT_EQ(q.time_s, 0.0f);
  EXPECT_EQ(velodyne::DataPacket{pkt}.top_of_hour_us, 2467108343u);  // README's top-of-hour

  PcapReader pos_reader(shared_path("data/lidar/extra/gadomski_position.pcap").string());
  ASSERT_EQ(pos_reader.next(d), PcapReader::Next::kDatagram);
  VelodynePosition pos;
  ASSERT_TRUE(dec.decode_position(d.payload, d.size, pos));
  EXPECT_EQ(pos.top_of_hour_us, 2467110195u);  // ~1.9 ms later than the data packet
  EXPECT_EQ(pos.pps_status, 2);
  EXPECT_EQ(std::strncmp(pos.nmea, "$GPRMC,214106,A", 15), 0);
}

TEST(Velodyne, Rejects1212BytePacket) {
  RAMP_REQUIRE_SHARED("data/lidar/extra/VLI-16-one-packet.pcap");
  VelodyneDecoder dec(params(LidarModel::kVlp16, 0.0, 0.5, 120.0),
                      builtin_calibration(LidarModel::kVlp16));
  auto scans =
      test::decode_capture(shared_path("data/lidar/extra/VLI-16-one-packet.pcap"), dec, 0, true);
  EXPECT_TRUE(scans.empty());
  EXPECT_EQ(dec.counters().packets, 1u);
  EXPECT_EQ(dec.counters().wrong_size, 1u);
  EXPECT_EQ(dec.counters().decoded, 0u);
}

TEST(Velodyne, ProductByteMismatchIsCountedAndOptional) {
  RAMP_REQUIRE_SHARED("data/lidar/extra/lidarutils_velodyne_vlp16.pcap");
  const auto path = shared_path("data/lidar/extra/lidarutils_velodyne_vlp16.pcap");
  auto p = params(LidarModel::kVlp16, 0.0, 0.5, 120.0);
  VelodyneDecoder strict(p, builtin_calibration(LidarModel::kVlp16));
  test::decode_capture(path.string(), strict, 2368, true);
  EXPECT_EQ(strict.counters().product_mismatch, 84u);  // the capture says HDL-32E (0x21)
  EXPECT_EQ(strict.counters().decoded, 0u);
  p.check_product_byte = false;
  VelodyneDecoder lax(p, builtin_calibration(LidarModel::kVlp16));
  auto scans = test::decode_capture(path.string(), lax, 2368, true);
  EXPECT_EQ(lax.counters().decoded, 84u);
  EXPECT_FALSE(scans.empty());
  // Its position packets claim an IP length of 1234 for 512 B of UDP payload.
  PcapReader reader(path.string());
  Datagram d;
  int positions = 0;
  while (reader.next(d) == PcapReader::Next::kDatagram) {
    if (d.dst_port == 8308) {
      EXPECT_EQ(d.size, 512u);
      ++positions;
    }
  }
  EXPECT_EQ(positions, 16);
  EXPECT_GT(reader.counters().length_mismatch, 0u);
}

TEST(Velodyne, HdlCaptureNamedVlp32) {
  RAMP_REQUIRE_SHARED("data/lidar/extra/lidarutils_velodyne_vlp32.pcap");
  auto p = params(LidarModel::kVlp32c, 0.0, 0.5, 120.0);
  VelodyneDecoder wrong(p, builtin_calibration(LidarModel::kVlp32c));
  test::decode_capture(shared_path("data/lidar/extra/lidarutils_velodyne_vlp32.pcap").string(),
                       wrong, 2368);
  EXPECT_EQ(wrong.counters().product_mismatch, 91u);
  p.model = LidarModel::kHdl32e;
  VelodyneDecoder right(p, builtin_calibration(LidarModel::kHdl32e));
  test::decode_capture(shared_path("data/lidar/extra/lidarutils_velodyne_vlp32.pcap").string(),
                       right, 2368);
  EXPECT_EQ(right.counters().decoded, 91u);
}

TEST(Velodyne, CorruptPacketsAreCountedNotFatal) {
  VelodyneDecoder dec(params(LidarModel::kVlp16, 0.0, 0.5, 120.0),
                      builtin_calibration(LidarModel::kVlp16));
  std::vector<std::uint8_t> pkt(velodyne::kDataPacketBytes, 0);
  for (int b = 0; b < 12; ++b) {
    pkt[b * 100] = 0xFF;
    pkt[b * 100 + 1] = 0xEE;
  }
  pkt[1205] = velodyne::kProductVlp16;
  pkt[1204] = velodyne::kReturnStrongest;
  EXPECT_EQ(dec.decode(pkt.data(), pkt.size(), 0.0), DecodeStatus::kOk);
  pkt[500] = 0x00;  // block 5 flag
  EXPECT_EQ(dec.decode(pkt.data(), pkt.size(), 0.0), DecodeStatus::kBadBlockFlag);
  EXPECT_EQ(dec.decode(pkt.data(), 100, 0.0), DecodeStatus::kWrongSize);
  EXPECT_EQ(dec.decode(nullptr, 0, 0.0), DecodeStatus::kWrongSize);
  EXPECT_EQ(dec.counters().bad_block_flag, 1u);
  EXPECT_EQ(dec.counters().wrong_size, 2u);
}

// The data packets (port 2368) of the MRPT VLP-16 sample, in order.
std::vector<std::vector<std::uint8_t>> mrpt_vlp16_data_packets() {
  PcapReader r(shared_path("data/lidar/mrpt_sample_velodyne_vlp16_gps.pcap").string());
  Datagram d;
  std::vector<std::vector<std::uint8_t>> pkts;
  while (r.next(d) == PcapReader::Next::kDatagram) {
    if (d.dst_port == 2368) pkts.emplace_back(d.payload, d.payload + d.size);
  }
  return pkts;
}

TEST(Velodyne, GapsOutOfOrderAndLatePacketsAreCounted) {
  RAMP_REQUIRE_SHARED("data/lidar/mrpt_sample_velodyne_vlp16_gps.pcap");
  std::vector<std::vector<std::uint8_t>> pkts = mrpt_vlp16_data_packets();
  ASSERT_EQ(pkts.size(), 293u);
  VelodyneDecoder dec(params(LidarModel::kVlp16, 0.0, 0.5, 120.0),
                      builtin_calibration(LidarModel::kVlp16));
  int late_idx = -1;
  for (std::size_t i = 0; i < pkts.size(); ++i) {
    if (i == 20 || i == 21) continue;  // two lost packets: one gap
    if (i == 40) {                     // 40 and 41 swapped: out of order
      dec.decode(pkts[41].data(), pkts[41].size(), 0.0);
      dec.decode(pkts[40].data(), pkts[40].size(), 0.0);
      ++i;
      continue;
    }
    dec.decode(pkts[i].data(), pkts[i].size(), 0.0);
    if (dec.assembler().scan_ready() && late_idx < 0) {
      dec.assembler().take_scan();
      late_idx = static_cast<int>(i);
      // The packet before the cut arrives again after it: late.
      EXPECT_EQ(dec.decode(pkts[i - 1].data(), pkts[i - 1].size(), 0.0), DecodeStatus::kLate);
    }
  }
  EXPECT_GE(late_idx, 0);
  // The lost pair; 39 -> 41 and 40 -> 42 around the swap.
  EXPECT_EQ(dec.counters().azimuth_gaps, 3u);
  EXPECT_EQ(dec.counters().out_of_order, 1u);
  EXPECT_EQ(dec.counters().late_packets, 1u);
}

// A silence of exactly 20 turns (2 s at 10 Hz): the azimuth goes on where it
// stopped, only the sensor clock jumps. The scan open before it ends there
// (the points after it were seen from elsewhere).
TEST(Velodyne, ASilenceEndsTheOpenScan) {
  RAMP_REQUIRE_SHARED("data/lidar/mrpt_sample_velodyne_vlp16_gps.pcap");
  std::vector<std::vector<std::uint8_t>> pkts = mrpt_vlp16_data_packets();
  ASSERT_GT(pkts.size(), 150u);
  VelodyneDecoder dec(params(LidarModel::kVlp16, 0.0, 0.5, 120.0),
                      builtin_calibration(LidarModel::kVlp16));
  const auto toh = [](const std::vector<std::uint8_t>& p) {
    std::uint32_t t;
    std::memcpy(&t, p.data() + 1200, 4);
    return t;
  };
  for (std::size_t i = 0; i < 100; ++i) dec.decode(pkts[i].data(), pkts[i].size(), 0.0);
  const std::uint64_t scans_before = dec.counters().scans;
  for (std::size_t i = 100; i < pkts.size(); ++i) {
    const std::uint32_t t = (toh(pkts[i]) + 2000000u) % 3600000000u;
    std::memcpy(pkts[i].data() + 1200, &t, 4);
    const auto st = dec.decode(pkts[i].data(), pkts[i].size(), 0.0);
    EXPECT_EQ(st, DecodeStatus::kOk) << i;
    if (i == 100) {
      EXPECT_EQ(dec.counters().silences, 1u);
      EXPECT_EQ(dec.counters().scans, scans_before + 1) << "the scan open at the silence ended";
      // The scan just ended holds no point from after the silence: it spans
      // at most a turn (0.1 s at 10 Hz), not 2 s.
      const core::ScanSlice scan = dec.assembler().take_scan();
      ASSERT_GT(scan.count, 0u);
      for (std::size_t k = 0; k < scan.count; ++k) ASSERT_LT(scan.points[k].time_s, 0.11f) << k;
    }
  }
  EXPECT_EQ(dec.counters().silences, 1u);
  EXPECT_EQ(dec.counters().azimuth_gaps, 0u);
  // The packets of one capture without a silence: none.
  VelodyneDecoder quiet(params(LidarModel::kVlp16, 0.0, 0.5, 120.0),
                        builtin_calibration(LidarModel::kVlp16));
  for (const auto& q : mrpt_vlp16_data_packets()) quiet.decode(q.data(), q.size(), 0.0);
  EXPECT_EQ(quiet.counters().silences, 0u);
}

}  // namespace
}  // namespace ramp::hal
