// The simulated LiDAR's wire, in-process: packets the LidarSim emits wait
// here until the robot's own driver (hal::LidarDriver, the same allowlist,
// port routing and decoder as on the robot) polls them, as from a socket.
// One thread; a fixed ring of packets, nothing allocates after construction.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <vector>

#include "app/sim/lidar_sim.hpp"
#include "ramp/hal/net/packet_source.hpp"

namespace ramp::sim {

class SimPacketSource final : public hal::PacketSource, public PacketSink {
 public:
  // drained: set whenever the queue runs empty, so a poll loop written for a
  // socket (LidarInput::run) returns once the simulated packets are consumed.
  SimPacketSource(std::uint16_t data_port, std::atomic<bool>& drained, std::size_t capacity = 64)
      : port_(data_port), drained_(drained), ring_(capacity), stamps_(capacity) {}

  void on_packet(std::span<const std::uint8_t> bytes, double stamp_s) noexcept override {
    if (count_ == ring_.size() || bytes.size() != hal::velodyne::kDataPacketBytes) {
      ++counters_.kernel_drops;  // as a full receive buffer would
      return;
    }
    const std::size_t i = (head_ + count_) % ring_.size();
    std::copy(bytes.begin(), bytes.end(), ring_[i].begin());
    stamps_[i] = stamp_s;
    ++count_;
  }

  Status next(hal::Datagram& out) noexcept override {
    if (count_ == 0) {
      ++counters_.idle_polls;
      drained_.store(true, std::memory_order_relaxed);
      return Status::kIdle;
    }
    out.payload = ring_[head_].data();
    out.size = hal::velodyne::kDataPacketBytes;
    out.src_ip = kLoopback;
    out.dst_ip = kLoopback;
    out.src_port = port_;
    out.dst_port = port_;
    out.stamp_s = stamps_[head_];
    head_ = (head_ + 1) % ring_.size();
    --count_;
    ++counters_.datagrams;
    return Status::kPacket;
  }

  hal::SourceCounters counters() const noexcept override { return counters_; }
  std::string error() const override { return {}; }

 private:
  static constexpr std::uint32_t kLoopback = 0x7F000001;  // 127.0.0.1, host order
  std::uint16_t port_;
  std::atomic<bool>& drained_;
  std::vector<std::array<std::uint8_t, hal::velodyne::kDataPacketBytes>> ring_;
  std::vector<double> stamps_;
  std::size_t head_ = 0, count_ = 0;
  hal::SourceCounters counters_;
};

}  // namespace ramp::sim
