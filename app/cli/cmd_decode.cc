// ramp decode: decode a LiDAR capture into one binary PCD per scan.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <string>
#include <string_view>

#include "app/cli/commands.hpp"
#include "app/io/pcd_writer.hpp"
#include "ramp/hal/lidar/lidar_driver.hpp"
#include "ramp/hal/net/pcap_source.hpp"

namespace ramp::app {
namespace {

constexpr const char* kUsage =
    "usage: ramp decode --pcap FILE --sensor vlp16|vlp32c|hdl32e|ouster\n"
    "                   [--calib FILE | --metadata FILE] [--cut-deg A]\n"
    "                   [--min-range M] [--max-range M] [--port P] [--no-product-check]\n"
    "                   --out DIR\n";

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
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "ramp decode: %s needs a value\n%s", argv[i], kUsage);
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--pcap")
      p.pcap_file = value();
    else if (a == "--sensor")
      sensor = value();
    else if (a == "--calib")
      p.calibration_file = value();
    else if (a == "--metadata")
      p.metadata_file = value();
    else if (a == "--cut-deg")
      p.cut_angle_deg = std::atof(value());
    else if (a == "--min-range")
      p.min_range_m = std::atof(value());
    else if (a == "--max-range")
      p.max_range_m = std::atof(value());
    else if (a == "--port")
      port = std::atoi(value());
    else if (a == "--no-product-check")
      p.check_product_byte = false;
    else if (a == "--out")
      out = value();
    else if (a == "--help" || a == "-h") {
      std::printf("%s", kUsage);
      return 0;
    } else {
      std::fprintf(stderr, "ramp decode: unknown argument %s\n%s", argv[i], kUsage);
      return 2;
    }
  }
  bool known = false;
  for (const auto& [name, model] : hal::kLidarModelNames) {
    if (name == sensor) {
      p.model = model;
      known = true;
    }
  }
  if (p.pcap_file.empty() || out.empty() || !known) {
    std::fprintf(stderr, "%s", kUsage);
    return 2;
  }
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
