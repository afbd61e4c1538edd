// The LiDAR driver the app uses: a packet source (live UDP or pcap replay,
// chosen by LidarParams::source) feeding the model's decoder, with the
// source allowlist and port routing, handing slices and scans to a consumer.
//
//   auto lidar = hal::LidarDriver::create(params);   // configure: may throw
//   struct Sink : hal::LidarConsumer { ... } sink;
//   while (running) {
//     if (lidar->poll(sink, 64) == hal::LidarDriver::Poll::kEnd) break;
//   }
//
// poll() is noexcept and allocation-free; it runs on the LiDAR thread and
// calls the consumer on that thread. Slice / scan pointers stay valid until
// the next scan closes (about one sensor turn): copy or consume before.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "ramp/core/types.hpp"
#include "ramp/hal/lidar/lidar_counters.hpp"
#include "ramp/hal/lidar/lidar_params.hpp"
#include "ramp/hal/lidar/ouster_decoder.hpp"
#include "ramp/hal/lidar/scan_assembler.hpp"
#include "ramp/hal/lidar/velodyne_decoder.hpp"
#include "ramp/hal/net/packet_source.hpp"

namespace ramp::hal {

class LidarConsumer {
 public:
  virtual ~LidarConsumer() = default;
  // A partial scan, every slice_deg of azimuth (Velodyne) or at a full frame (Ouster).
  virtual void on_slice(const core::ScanSlice& /*slice*/) noexcept {}
  // A closed scan (complete or cut short, see info.complete).
  virtual void on_scan(const core::ScanSlice& /*scan*/, const ScanInfo& /*info*/) noexcept {}
  // A Velodyne position packet (GPS / PPS status).
  virtual void on_position(const VelodynePosition& /*pos*/) noexcept {}
};

class LidarDriver {
 public:
  enum class Poll { kPackets, kIdle, kEnd, kError };

  // Builds the source from params (UDP receiver or pcap replay) and the
  // decoder (calibration_file / metadata_file loaded here). Throws on error.
  static std::unique_ptr<LidarDriver> create(const LidarParams& params);
  // The source create() would use (UDP receiver or pcap replay), for callers
  // that wrap it (the runtime times the waits in next()). Throws on error.
  static std::unique_ptr<PacketSource> make_source(const LidarParams& params);
  // Same with an explicit source (tests, benchmarks).
  LidarDriver(const LidarParams& params, std::unique_ptr<PacketSource> source);

  // Handles up to max_packets datagrams. kEnd: the recording is over (the
  // last partial scan has been handed out); kIdle: no packet within the
  // poll timeout.
  Poll poll(LidarConsumer& consumer, int max_packets) noexcept;

  // A snapshot (any thread).
  LidarCounters counters() const noexcept;
  SourceCounters source_counters() const noexcept { return source_->counters(); }
  PacketSource& source() noexcept { return *source_; }
  ScanAssembler& assembler() noexcept;
  const LidarParams& params() const noexcept { return params_; }

 private:
  void deliver(LidarConsumer& consumer) noexcept;

  LidarParams params_;
  std::unique_ptr<PacketSource> source_;
  std::optional<VelodyneDecoder> velodyne_;
  std::optional<OusterDecoder> ouster_;
  std::vector<std::uint32_t> allowed_;
  rt::Counter wrong_source_;
  bool ended_ = false;
};

}  // namespace ramp::hal
