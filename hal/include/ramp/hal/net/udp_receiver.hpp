// Live LiDAR UDP receiver: one socket per port (data, position), recvmmsg
// batches into buffers allocated at construction, a large SO_RCVBUF
// (SO_RCVBUFFORCE when permitted), kernel receive timestamps
// (SO_TIMESTAMPNS, CLOCK_REALTIME) and kernel drop counts (SO_RXQ_OVFL).
// The source allowlist is applied by the LidarDriver (it counts wrong_source).
// Construction throws std::system_error if a socket cannot be bound.
// next(): noexcept, allocation-free; waits up to poll_timeout_ms. One thread.
#pragma once

#include <sys/socket.h>

#include <cstdint>
#include <string>
#include <vector>

#include "ramp/hal/net/packet_source.hpp"

namespace ramp::hal {

struct UdpReceiverConfig {
  std::string bind_address = "0.0.0.0";
  std::vector<int> ports;  // 1 or 2 (data, position); 0 entries are skipped
  int receive_buffer_bytes = 20 * 1024 * 1024;
  int batch = 64;
  int buffer_bytes = 65536;  // per datagram (Ouster 128-beam: 24,832 B)
  int poll_timeout_ms = 100;
};

class UdpReceiver final : public PacketSource {
 public:
  explicit UdpReceiver(const UdpReceiverConfig& config);
  ~UdpReceiver() override;
  UdpReceiver(const UdpReceiver&) = delete;
  UdpReceiver& operator=(const UdpReceiver&) = delete;

  Status next(Datagram& out) noexcept override;
  SourceCounters counters() const noexcept override { return counters_; }
  std::string error() const override;
  // The receive buffer the kernel actually granted (bytes, per socket).
  int granted_receive_buffer_bytes() const noexcept { return granted_rcvbuf_; }
  // The bound port of socket i (useful with port 0 in tests).
  int bound_port(std::size_t i) const noexcept;

 private:
  bool fill(std::size_t socket_index) noexcept;

  std::vector<int> fds_;
  std::vector<int> local_ports_;
  int batch_, buffer_bytes_, timeout_ms_;
  std::vector<std::uint8_t> storage_;
  std::vector<struct mmsghdr> msgs_;
  std::vector<struct iovec> iovs_;
  std::vector<struct sockaddr_storage> addrs_;
  std::vector<std::uint8_t> controls_;
  std::size_t control_bytes_ = 0;
  int filled_ = 0, cursor_ = 0;
  std::size_t filled_socket_ = 0, next_socket_ = 0;
  std::vector<std::uint32_t> last_ovfl_;
  int granted_rcvbuf_ = 0;
  SourceCounters counters_;
  int last_errno_ = 0;
};

}  // namespace ramp::hal
