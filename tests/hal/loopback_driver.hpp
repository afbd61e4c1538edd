// A VLP-32C LidarDriver on an ephemeral loopback UDP port, for the receiver
// tests and the loopback benchmark (which send packets to `port`).
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "ramp/hal/lidar/lidar_driver.hpp"
#include "ramp/hal/net/udp_receiver.hpp"

namespace ramp::test {

struct LoopbackDriver {
  std::unique_ptr<hal::LidarDriver> driver;
  int port = 0;
};

inline LoopbackDriver make_loopback_vlp32c_driver(int poll_timeout_ms,
                                                  std::vector<std::string> allowed_sources = {}) {
  hal::UdpReceiverConfig rc;
  rc.bind_address = "127.0.0.1";
  rc.ports = {0};
  rc.poll_timeout_ms = poll_timeout_ms;
  auto rx = std::make_unique<hal::UdpReceiver>(rc);
  LoopbackDriver out;
  out.port = rx->bound_port(0);
  hal::LidarParams p;
  p.model = hal::LidarModel::kVlp32c;
  p.data_port = out.port;
  p.position_port = 0;
  p.allowed_sources = std::move(allowed_sources);
  out.driver = std::make_unique<hal::LidarDriver>(p, std::move(rx));
  return out;
}

}  // namespace ramp::test
