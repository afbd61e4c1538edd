// LiDAR driver parameters.
#pragma once

#include <string>
#include <vector>

#include "ramp/core/param_schema.hpp"

namespace ramp::hal {

enum class LidarModel { kVlp16, kVlp32c, kHdl32e, kOuster };
inline constexpr core::ChoiceNames<LidarModel, 4> kLidarModelNames{
    {{"vlp16", LidarModel::kVlp16},
     {"vlp32c", LidarModel::kVlp32c},
     {"hdl32e", LidarModel::kHdl32e},
     {"ouster", LidarModel::kOuster}}};

enum class LidarSourceKind { kUdp, kPcap };
inline constexpr core::ChoiceNames<LidarSourceKind, 2> kLidarSourceNames{
    {{"udp", LidarSourceKind::kUdp}, {"pcap", LidarSourceKind::kPcap}}};

// Sensor mounting: sensor frame in base_link (REP-103).
struct Extrinsics {
  double x_m = 0.0, y_m = 0.0, z_m = 0.0;
  double roll_deg = 0.0, pitch_deg = 0.0, yaw_deg = 0.0;
  template <class V>
  void visit(V& v) {
    v.value("x_m", x_m, -10.0, 10.0, "m", "sensor origin in base_link");
    v.value("y_m", y_m, -10.0, 10.0, "m", "sensor origin in base_link");
    v.value("z_m", z_m, -10.0, 10.0, "m", "sensor origin in base_link");
    v.value("roll_deg", roll_deg, -180.0, 180.0, "deg", "sensor roll in base_link");
    v.value("pitch_deg", pitch_deg, -180.0, 180.0, "deg", "sensor pitch in base_link");
    v.value("yaw_deg", yaw_deg, -180.0, 180.0, "deg", "sensor yaw in base_link");
  }
};

struct LidarParams {
  LidarModel model = LidarModel::kVlp16;
  LidarSourceKind source = LidarSourceKind::kUdp;
  std::string pcap_file;      // source pcap
  double replay_rate = 1.0;   // source pcap: 1 = recorded pace, 2 = twice as fast, 0 = no pacing
  int recv_batch = 64;        // datagrams per recvmmsg
  int poll_timeout_ms = 100;  // how long a UDP poll waits before reporting idle
  std::string bind_address = "0.0.0.0";
  int data_port = 2368;
  int position_port = 8308;
  std::vector<std::string> allowed_sources;  // empty: any source
  std::string calibration_file;              // Velodyne; empty: built-in table
  std::string metadata_file;                 // Ouster metadata JSON
  bool check_product_byte = true;            // false: decode a mislabelled sensor (counted)
  double cut_angle_deg = 0.0;
  double slice_deg = 90.0;
  double min_range_m = 0.5;
  double max_range_m = 100.0;
  int receive_buffer_bytes = 20 * 1024 * 1024;
  Extrinsics extrinsics;

  template <class V>
  void visit(V& v) {
    v.choice("model", model, kLidarModelNames, "sensor model; checked against the packets");
    v.choice("source", source, kLidarSourceNames, "where packets come from: live UDP or a pcap");
    v.text("pcap_file", pcap_file, "capture to replay (source pcap)");
    v.value("replay_rate", replay_rate, 0.0, 1000.0, "",
            "pcap pace: 1 recorded rate, 0 as fast as possible");
    v.value("recv_batch", recv_batch, 1, 1024, "", "datagrams per recvmmsg call");
    v.value("poll_timeout_ms", poll_timeout_ms, 1, 10000, "ms",
            "a UDP poll returns idle after this long without packets");
    v.text("bind_address", bind_address, "local address the UDP sockets bind to");
    v.value("data_port", data_port, 1, 65535, "", "UDP port of data packets");
    v.value("position_port", position_port, 0, 65535, "", "UDP port of position packets (0 off)");
    v.text_list("allowed_sources", allowed_sources, "source IPv4 addresses accepted (empty: any)");
    v.text("calibration_file", calibration_file, "Velodyne calibration YAML (empty: built-in)");
    v.text("metadata_file", metadata_file, "Ouster metadata JSON");
    v.value("check_product_byte", check_product_byte, 0, 1, "",
            "drop packets whose product byte / profile is not the model's (false: count only)");
    v.value("cut_angle_deg", cut_angle_deg, 0.0, 360.0, "deg", "azimuth where a scan ends");
    v.value("slice_deg", slice_deg, 10.0, 360.0, "deg", "azimuth width of a partial scan");
    v.value("min_range_m", min_range_m, 0.0, 10.0, "m", "returns closer than this are dropped");
    v.value("max_range_m", max_range_m, 1.0, 500.0, "m", "returns farther than this are dropped");
    v.value("receive_buffer_bytes", receive_buffer_bytes, 65536, 1 << 30, "B", "SO_RCVBUF");
    v.section("extrinsics", extrinsics);
  }
};

}  // namespace ramp::hal
