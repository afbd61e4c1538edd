// The simulated LiDAR's wire for hardware in the loop: every complete packet
// is sent as one UDP datagram to address:port (127.0.0.1, or a ramp on another
// computer) at once, so the robot's
// receiver sees them paced by the simulated firing times, as from a sensor.
// Single-threaded; send() failures are counted (a full socket buffer drops,
// as a switch would), never thrown.
#pragma once

#include <cstdint>
#include <string>

#include "app/sim/lidar_sim.hpp"

namespace ramp::sim {

class UdpPacketSink final : public PacketSink {
 public:
  // Throws std::system_error when no socket can be made (or address is no
  // IPv4 address).
  explicit UdpPacketSink(std::uint16_t port, const std::string& address = "127.0.0.1");
  ~UdpPacketSink() override;
  UdpPacketSink(const UdpPacketSink&) = delete;
  UdpPacketSink& operator=(const UdpPacketSink&) = delete;

  void on_packet(std::span<const std::uint8_t> bytes, double stamp_s) noexcept override;
  // Drill hook: while muted, packets are dropped before the wire (counted).
  void set_muted(bool muted) noexcept { muted_ = muted; }

  [[nodiscard]] std::uint64_t sent() const noexcept { return sent_; }
  [[nodiscard]] std::uint64_t failed() const noexcept { return failed_; }
  [[nodiscard]] std::uint64_t muted_packets() const noexcept { return muted_count_; }
  // The address the packets leave from (the robot's allowlist entry).
  [[nodiscard]] std::string source_address() const;

 private:
  int fd_ = -1;
  std::uint16_t port_;
  bool muted_ = false;
  std::uint64_t sent_ = 0, failed_ = 0, muted_count_ = 0;
};

// A UDP port on 127.0.0.1 that nothing is bound to now (bind to port 0).
[[nodiscard]] std::uint16_t free_udp_port();

}  // namespace ramp::sim
