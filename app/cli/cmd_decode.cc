// ramp decode: decode a LiDAR capture into one binary PCD per scan.
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>

#include "app/cli/arg_parse.hpp"
#include "app/cli/commands.hpp"
#include "app/io/pcd_writer.hpp"
#include "ramp/hal/lidar/lidar_driver.hpp"
#include "ramp/hal/net/pcap_source.hpp"

namespace ramp::app {
namespace {

struct Writer : hal::LidarConsumer {
  std::string dir;
  int scans = 0;
  bool failed = false;
  void on_scan(const core::ScanSlice& scan, const hal::ScanInfo& info) noexcept override {
    char name[64];
    std::snprintf(name, sizeof name, "scan_%04d.pcd", scans);
    try {
      write_pcd_xyzirt((std::filesystem::path(dir) / name).string(), scan);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "ramp decode: %s\n", e.what());
      failed = true;
    }
    std::printf("%s  points %zu  coverage %.1f deg  %s\n", name, scan.count, info.coverage_deg,
                info.complete ? "complete" : "partial");
    ++scans;
  }
};

}  // namespace

int cmd_decode(int argc, char** argv) {
  hal::LidarParams p;
  p.source = hal::LidarSourceKind::kPcap;
  p.replay_rate = 0.0;  // as fast as possible
  p.min_range_m = 0.3;
  p.max_range_m = 300.0;
  std::string sensor, out;
  int port = 0;
  CLI::App app("Decode a LiDAR capture into one binary PCD per scan (x y z intensity ring time).",
               "ramp decode");
  setup_command(app);
  app.add_option("--pcap", p.pcap_file, "the capture")->required()->type_name("FILE");
  add_choice(
      app, "--sensor", choice_names(hal::kLidarModelNames),
      [&](std::size_t i) {
        sensor = std::string(hal::kLidarModelNames[i].first);
        p.model = hal::kLidarModelNames[i].second;
      },
      "the sensor's model")
      ->required();
  app.add_option("--calib", p.calibration_file, "Velodyne calibration file")->type_name("FILE");
  app.add_option("--metadata", p.metadata_file, "Ouster metadata JSON")->type_name("FILE");
  add_number(app, "--cut-deg", p.cut_angle_deg, NumberRange{.lo = 0.0, .hi = 360.0},
             "azimuth where one scan ends (deg)")
      ->type_name("A");
  add_number(app, "--min-range", p.min_range_m, kNonNegative, "nearer returns are dropped (m)")
      ->type_name("M");
  add_number(app, "--max-range", p.max_range_m, kPositive, "farther returns are dropped (m)")
      ->type_name("M");
  add_integer(app, "--port", port, 0, 65535,
              "UDP data port in the capture (0: the model's, 2368 or Ouster's 7502)")
      ->type_name("P");
  app.add_flag_callback(
      "--no-product-check", [&p] { p.check_product_byte = false; },
      "decode packets whose product byte / profile names another model");
  app.add_option("--out", out, "directory for scan_NNNN.pcd")->required()->type_name("DIR");
  if (const auto rc = parse_command_line(app, argc, argv)) return *rc;
  if (p.model == hal::LidarModel::kOuster) {
    p.data_port = port != 0 ? port : 7502;
    p.position_port = 7503;
  } else {
    p.data_port = port != 0 ? port : 2368;
    p.position_port = 8308;
  }
  try {
    std::filesystem::create_directories(out);
    auto driver = hal::LidarDriver::create(p);
    Writer w;
    w.dir = out;
    while (driver->poll(w, 256) == hal::LidarDriver::Poll::kPackets) {
    }
    const hal::LidarCounters& c = driver->counters();
    std::printf(
        "scans %d  packets %llu  decoded %llu  wrong_size %llu  bad_block_flag %llu  "
        "product_mismatch %llu  azimuth_gaps %llu  out_of_order %llu  late %llu  bad_column %llu  "
        "position %llu\n",
        w.scans, (unsigned long long)c.packets, (unsigned long long)c.decoded,
        (unsigned long long)c.wrong_size, (unsigned long long)c.bad_block_flag,
        (unsigned long long)c.product_mismatch, (unsigned long long)c.azimuth_gaps,
        (unsigned long long)c.out_of_order, (unsigned long long)c.late_packets,
        (unsigned long long)c.bad_column, (unsigned long long)c.position_packets);
    if (c.product_mismatch > 0 && p.check_product_byte) {
      std::fprintf(
          stderr,
          "ramp decode: %llu packets say another model than --sensor %s (product byte / "
          "profile); dropped. Check --sensor, or --no-product-check for a mislabelled unit\n",
          (unsigned long long)c.product_mismatch, sensor.c_str());
    }
    if (c.packets > 0 && c.decoded == 0) {
      std::fprintf(stderr, "ramp decode: no packet could be decoded as %s\n", sensor.c_str());
      return 1;
    }
    return w.failed ? 1 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ramp decode: %s\n", e.what());
    return 1;
  }
}

}  // namespace ramp::app
