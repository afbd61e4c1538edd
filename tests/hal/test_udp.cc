// UDP receiver on loopback: a sender thread replays a VLP-32C capture.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <thread>
#include <vector>

#include "ramp/hal/lidar/lidar_driver.hpp"
#include "ramp/hal/net/pcap_reader.hpp"
#include "ramp/hal/net/udp_receiver.hpp"
#include "loopback_driver.hpp"
#include "shared_data.hpp"

namespace ramp::hal {
namespace {

using test::shared_path;

std::vector<std::vector<std::uint8_t>> load(const std::string& path, int port) {
  std::vector<std::vector<std::uint8_t>> out;
  PcapReader r(path);
  Datagram d;
  while (r.next(d) == PcapReader::Next::kDatagram) {
    if (d.dst_port == port) out.emplace_back(d.payload, d.payload + d.size);
  }
  return out;
}

void send_all(const std::vector<std::vector<std::uint8_t>>& pkts, int port, int pause_every) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  int i = 0;
  for (const auto& p : pkts) {
    ::sendto(fd, p.data(), p.size(), 0, reinterpret_cast<sockaddr*>(&a), sizeof a);
    if (pause_every > 0 && ++i % pause_every == 0)
      std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  ::close(fd);
}

struct Sink : LidarConsumer {
  std::size_t scans = 0, points = 0, positions = 0;
  void on_scan(const core::ScanSlice& s, const ScanInfo&) noexcept override {
    ++scans;
    points += s.count;
  }
  void on_position(const VelodynePosition&) noexcept override { ++positions; }
};

TEST(UdpReceiver, LoopbackVlp32StreamThroughTheDriver) {
  RAMP_REQUIRE_SHARED("data/lidar/nebula_vlp32_from_db3.pcap");
  const auto pkts = load(shared_path("data/lidar/nebula_vlp32_from_db3.pcap").string(), 2368);
  ASSERT_EQ(pkts.size(), 379u);
  UdpReceiverConfig rc;
  rc.bind_address = "127.0.0.1";
  rc.ports = {0, 0};  // ephemeral data and position ports
  rc.poll_timeout_ms = 200;
  auto rx = std::make_unique<UdpReceiver>(rc);
  const int data_port = rx->bound_port(0), pos_port = rx->bound_port(1);
  EXPECT_GT(rx->granted_receive_buffer_bytes(), 200000);
  LidarParams p;
  p.model = LidarModel::kVlp32c;
  p.data_port = data_port;
  p.position_port = pos_port;
  p.allowed_sources = {"127.0.0.1"};
  p.cut_angle_deg = 180.0;
  LidarDriver driver(p, std::move(rx));

  std::vector<std::vector<std::uint8_t>> pos(3, std::vector<std::uint8_t>(512, 0));
  std::thread tx([&] {
    send_all(pkts, data_port, 16);
    send_all(pos, pos_port, 0);
    std::vector<std::vector<std::uint8_t>> bad(5, std::vector<std::uint8_t>(1212, 0));
    send_all(bad, data_port, 0);
  });
  Sink sink;
  int idle = 0;
  while (idle < 2) {
    const auto r = driver.poll(sink, 64);
    if (r == LidarDriver::Poll::kIdle) ++idle;
    ASSERT_NE(r, LidarDriver::Poll::kError);
  }
  tx.join();
  const auto& c = driver.counters();
  const auto sc = driver.source_counters();
  EXPECT_EQ(sc.datagrams, 379u + 3u + 5u);
  EXPECT_EQ(sc.kernel_drops, 0u);
  EXPECT_EQ(c.decoded, 379u);
  EXPECT_EQ(c.wrong_size, 5u);
  EXPECT_EQ(sink.positions, 3u);
  EXPECT_EQ(sink.scans, 5u);  // as decoding the file: 5 crossings of azimuth 180
  EXPECT_EQ(c.wrong_source, 0u);
}

TEST(UdpReceiver, AllowlistDropsOtherSources) {
  RAMP_REQUIRE_SHARED("data/lidar/nebula_vlp32_from_db3.pcap");
  auto pkts = load(shared_path("data/lidar/nebula_vlp32_from_db3.pcap").string(), 2368);
  pkts.resize(50);
  auto loop = test::make_loopback_vlp32c_driver(/*poll_timeout_ms=*/100, {"192.168.1.201"});
  const int port = loop.port;
  LidarDriver& driver = *loop.driver;
  std::thread tx([&] { send_all(pkts, port, 0); });
  Sink sink;
  int idle = 0;
  while (idle < 2) {
    if (driver.poll(sink, 64) == LidarDriver::Poll::kIdle) ++idle;
  }
  tx.join();
  EXPECT_EQ(driver.counters().wrong_source, 50u);
  EXPECT_EQ(driver.counters().decoded, 0u);
}

TEST(UdpReceiver, BindErrorsThrow) {
  UdpReceiverConfig rc;
  rc.bind_address = "not-an-address";
  rc.ports = {0};
  EXPECT_THROW(UdpReceiver{rc}, std::invalid_argument);
  rc.bind_address = "127.0.0.1";
  rc.ports = {0};
  UdpReceiver a(rc);
  rc.ports = {a.bound_port(0)};
  // A second receiver on a port in use must fail loudly, not share the stream.
  EXPECT_THROW(UdpReceiver{rc}, std::system_error);
}

}  // namespace
}  // namespace ramp::hal
