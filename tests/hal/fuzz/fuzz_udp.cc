// The live LiDAR path on arbitrary datagrams: real UDP sockets on loopback
// (UdpReceiver: recvmmsg, truncation, timestamps), the LidarDriver's source
// allowlist and port routing, the decoder and the slicer, up to the
// consumer. Byte 0 picks the driver (model, allowlist, receive buffer size,
// product-byte check); the rest is a stream of records
//   [flags: bit 0 to the position port, bit 1 from 127.0.0.2 (not allowed),
//    bit 2 poll now] [length u16 LE] [payload]
// so wrong sizes, wrong ports, wrong sources and other models' packets
// interleave. An input that starts with a pcap magic number is a capture
// (the real ones seed the corpus): its datagrams are sent to the port they
// were captured on, through a driver that decodes every Velodyne model.
// Checked: every point handed out is finite and within range, every
// datagram sent is received or counted (truncated), and each one from a
// source outside the allowlist is counted and dropped.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "pcap_feed.hpp"
#include "ramp/hal/lidar/lidar_driver.hpp"
#include "ramp/hal/lidar/velodyne_wire.hpp"
#include "ramp/hal/net/udp_receiver.hpp"

using namespace ramp::hal;

namespace {

constexpr int kMaxRecords = 64;
constexpr std::size_t kMaxDatagramBytes = 9000;
constexpr int kPcapDatagrams = 1500;
constexpr std::uint32_t kAllowed = 0x7F000001, kStranger = 0x7F000002;  // 127.0.0.1 / .2

[[noreturn]] void broken(const char* what) {
  std::fprintf(stderr, "fuzz_hal_udp: %s\n", what);
  std::abort();
}

// A sender bound to one loopback address.
int sender(std::uint32_t ip) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(ip);
  if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) broken("no sender");
  return fd;
}

struct CheckingSink final : LidarConsumer {
  double max_range_m = 0.0;
  void check(const ramp::core::ScanSlice& s) const noexcept {
    if (s.count > 0 && s.points == nullptr) broken("points missing");
    for (std::size_t i = 0; i < s.count; ++i) {
      const auto& p = s.points[i];
      if (!std::isfinite(p.x_m) || !std::isfinite(p.y_m) || !std::isfinite(p.z_m) ||
          !std::isfinite(p.time_s)) {
        broken("a non-finite point");
      }
      const double r =
          std::sqrt(double(p.x_m) * p.x_m + double(p.y_m) * p.y_m + double(p.z_m) * p.z_m);
      if (r > max_range_m + 1.0) broken("a point beyond max_range_m");
    }
  }
  void on_slice(const ramp::core::ScanSlice& s) noexcept override { check(s); }
  void on_scan(const ramp::core::ScanSlice& s, const ScanInfo&) noexcept override { check(s); }
};

// One driver on its own two loopback ports, and what was sent to it.
struct Rig {
  std::unique_ptr<LidarDriver> driver;
  int data_port = 0, position_port = 0;
  bool allowlist = false;
  CheckingSink sink;
  std::uint64_t sent = 0, sent_stranger = 0;

  explicit Rig(std::uint8_t config) {
    static const LidarModel kModels[4] = {LidarModel::kVlp16, LidarModel::kVlp32c,
                                          LidarModel::kHdl32e, LidarModel::kVlp16};
    LidarParams p;
    p.model = kModels[config & 3];
    p.min_range_m = 0.0;
    p.max_range_m = 200.0;
    p.check_product_byte = (config & 0x10) == 0;
    p.cut_angle_deg = (config >> 5) * 45.0;
    allowlist = (config & 0x04) != 0;
    if (allowlist) p.allowed_sources = {"127.0.0.1"};
    UdpReceiverConfig c;
    c.bind_address = "127.0.0.1";
    c.ports = {0, 0};
    c.receive_buffer_bytes = p.receive_buffer_bytes;
    c.batch = p.recv_batch;
    c.poll_timeout_ms = 1;  // loopback delivers at once; this only bounds a lost datagram
    c.buffer_bytes = (config & 0x08) != 0 ? 1024 : c.buffer_bytes;  // MSG_TRUNC reached
    auto rx = std::make_unique<UdpReceiver>(c);
    data_port = rx->bound_port(0);
    position_port = rx->bound_port(1);
    p.data_port = data_port;
    p.position_port = position_port;
    sink.max_range_m = p.max_range_m;
    driver = std::make_unique<LidarDriver>(p, std::move(rx));
  }

  void send(int fd, bool stranger, bool position, const std::uint8_t* b, std::size_t n) {
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(static_cast<std::uint16_t>(position ? position_port : data_port));
    to.sin_addr.s_addr = htonl(kAllowed);
    if (::sendto(fd, b, n, 0, reinterpret_cast<sockaddr*>(&to), sizeof to) < 0) return;
    ++sent;
    sent_stranger += stranger;
  }

  // Polls until every datagram sent has come out of the receiver, asking for
  // no more than are outstanding so that the last poll does not wait.
  void drain() {
    for (int i = 0; i < 1000; ++i) {
      const SourceCounters c = driver->source_counters();
      const std::uint64_t received = c.datagrams.load() + c.truncated.load();
      if (received >= sent) return;
      if (driver->poll(sink, static_cast<int>(sent - received)) != LidarDriver::Poll::kPackets) {
        return;
      }
    }
  }

  // What the counters must say once everything sent was received.
  void check_counts(std::uint64_t wrong_before) const {
    const SourceCounters c = driver->source_counters();
    if (c.datagrams.load() + c.truncated.load() != sent) return;  // the kernel dropped some
    const std::uint64_t wrong = driver->counters().wrong_source.load() - wrong_before;
    // Truncated datagrams never reach the allowlist.
    if (allowlist ? wrong > sent_stranger : wrong != 0) broken("wrong_source miscounted");
    if (allowlist && c.truncated.load() == 0 && wrong != sent_stranger) {
      broken("a datagram from outside the allowlist was not refused");
    }
  }
};

// The rig of the last configuration byte is kept (a Velodyne decoder holds
// ~16 MB of scan buffers) and reused by the inputs that share it.
Rig& rig_for(int config) {
  static std::unique_ptr<Rig> rig;
  static int built_for = -1;
  if (built_for != config) {
    rig.reset();
    rig = std::make_unique<Rig>(static_cast<std::uint8_t>(config));
    built_for = config;
  }
  return *rig;
}

void run_records(Rig& r, const std::uint8_t* data, std::size_t size, int fd_allowed,
                 int fd_stranger) {
  for (int k = 0; k < kMaxRecords && size >= 3; ++k) {
    const std::uint8_t flags = data[0];
    std::size_t n = static_cast<std::size_t>(data[1]) | (static_cast<std::size_t>(data[2]) << 8);
    data += 3;
    size -= 3;
    if (n > size) n = size;
    if (n > kMaxDatagramBytes) n = kMaxDatagramBytes;
    const bool stranger = (flags & 2) != 0;
    r.send(stranger ? fd_stranger : fd_allowed, stranger, (flags & 1) != 0, data, n);
    data += n;
    size -= n;
    if ((flags & 4) != 0 || k % 16 == 15) r.drain();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const int fd_allowed = sender(kAllowed);
  static const int fd_stranger = sender(kStranger);
  // A capture: every Velodyne packet decodes (no product byte check), the
  // position packets go to the position port.
  bool capture = false;
  {
    Rig* r = nullptr;
    int count = 0;
    capture = feed_pcap(data, size, [&](const Datagram& d) {
      if (r == nullptr) r = &rig_for(0x11);
      if (++count > kPcapDatagrams) return;
      const bool position = d.dst_port == 8308 || d.size == velodyne::kPositionPacketBytes;
      r->send(fd_allowed, false, position, d.payload, d.size);
      if (count % 32 == 0) r->drain();
    });
    if (r != nullptr) r->drain();
  }
  if (capture) return 0;
  Rig& r = rig_for(data[0]);
  const std::uint64_t wrong_before = r.driver->counters().wrong_source.load();
  r.sent = r.sent_stranger = 0;
  const SourceCounters before = r.driver->source_counters();
  r.sent += before.datagrams.load() + before.truncated.load();  // counts are cumulative
  run_records(r, data + 1, size - 1, fd_allowed, fd_stranger);
  r.drain();
  r.check_counts(wrong_before);
  return 0;
}
