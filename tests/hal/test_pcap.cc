// pcap reader: link types, IP fragment reassembly (Ouster 128-beam packets
// arrive in ~17 fragments on a 1500 B MTU), replay pacing.
#include <arpa/inet.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <vector>

#include "capture_util.hpp"
#include "ramp/hal/lidar/ouster_decoder.hpp"
#include "ramp/hal/net/pcap_source.hpp"
#include "shared_data.hpp"

namespace ramp::hal {
namespace {

using test::shared_path;

// Writes a classic little-endian pcap (Ethernet) with each datagram split
// into IPv4 fragments of at most `mtu` bytes of IP packet.
class PcapWriter {
 public:
  explicit PcapWriter(const std::string& path) : f_(std::fopen(path.c_str(), "wb")) {
    const std::uint32_t hdr[6] = {0xa1b2c3d4, 0x00040002, 0, 0, 262144, 1};
    std::fwrite(hdr, 4, 6, f_);
  }
  ~PcapWriter() { std::fclose(f_); }
  void datagram(const Datagram& d, std::uint16_t id, std::size_t mtu, bool reverse = false) {
    std::vector<std::uint8_t> udp(8 + d.size);
    put16(udp.data(), d.src_port);
    put16(udp.data() + 2, d.dst_port);
    put16(udp.data() + 4, static_cast<std::uint16_t>(udp.size()));
    std::memcpy(udp.data() + 8, d.payload, d.size);
    const std::size_t per = ((mtu - 20) / 8) * 8;
    std::vector<std::pair<std::size_t, std::size_t>> frags;
    for (std::size_t off = 0; off < udp.size(); off += per) {
      frags.emplace_back(off, std::min(per, udp.size() - off));
    }
    if (reverse) std::reverse(frags.begin(), frags.end());
    for (auto [off, len] : frags) {
      std::vector<std::uint8_t> f(14 + 20 + len, 0);
      f[12] = 0x08;  // IPv4
      std::uint8_t* ip = f.data() + 14;
      ip[0] = 0x45;
      put16(ip + 2, static_cast<std::uint16_t>(20 + len));
      put16(ip + 4, id);
      const bool more = off + len < udp.size();
      put16(ip + 6, static_cast<std::uint16_t>((more ? 0x2000 : 0) | (off / 8)));
      ip[8] = 64;
      ip[9] = 17;
      put32(ip + 12, d.src_ip);
      put32(ip + 16, d.dst_ip);
      std::memcpy(ip + 20, udp.data() + off, len);
      const std::uint32_t rec[4] = {
          static_cast<std::uint32_t>(d.stamp_s),
          static_cast<std::uint32_t>((d.stamp_s - std::uint32_t(d.stamp_s)) * 1e6),
          static_cast<std::uint32_t>(f.size()), static_cast<std::uint32_t>(f.size())};
      std::fwrite(rec, 4, 4, f_);
      std::fwrite(f.data(), 1, f.size(), f_);
    }
  }

 private:
  static void put16(std::uint8_t* p, std::uint16_t v) {
    p[0] = v >> 8;
    p[1] = v & 0xFF;
  }
  static void put32(std::uint8_t* p, std::uint32_t v) {
    put16(p, v >> 16);
    put16(p + 2, v & 0xFFFF);
  }
  std::FILE* f_;
};

TEST(Pcap, ReassemblesFragmentedOusterPackets) {
  RAMP_REQUIRE_SHARED("data/lidar/ouster_OS-2-128-U1_v2.3.0_1024x10_RNG19.pcap");
  const auto src = shared_path("data/lidar/ouster_OS-2-128-U1_v2.3.0_1024x10_RNG19.pcap").string();
  const std::string frag = ::testing::TempDir() + "/ouster_fragmented.pcap";
  std::size_t lidar = 0;
  {
    PcapReader in(src);
    PcapWriter out(frag);
    Datagram d;
    std::uint16_t id = 1;
    while (in.next(d) == PcapReader::Next::kDatagram) {
      // Odd datagrams' fragments out of order, as switches sometimes deliver.
      out.datagram(d, id, 1500, id % 2 == 1);
      ++id;
      lidar += d.dst_port == 7502;
    }
  }
  ASSERT_EQ(lidar, 64u);
  PcapReader reader(frag);
  Datagram d;
  std::size_t n = 0;
  while (reader.next(d) == PcapReader::Next::kDatagram) {
    if (d.dst_port == 7502) {
      EXPECT_EQ(d.size, 24832u);
      ++n;
    }
  }
  EXPECT_EQ(n, 64u);
  EXPECT_EQ(reader.counters().reassembled, 64u);  // the 48 B IMU packets are not fragmented
  EXPECT_GE(reader.counters().fragments, 64u * 17);

  LidarParams p;
  p.model = LidarModel::kOuster;
  p.min_range_m = 0.0;
  OusterDecoder dec(p, load_ouster_metadata(
                           shared_path("data/lidar/ouster_OS-2-128-U1_v2.3.0_1024x10_RNG19.json")));
  auto scans = test::decode_capture(frag, dec, 7502, true);
  ASSERT_EQ(scans.size(), 1u);
  EXPECT_TRUE(scans[0].info.complete);
}

TEST(Pcap, GarbageAndMissingFiles) {
  EXPECT_THROW(PcapReader("/nonexistent.pcap"), std::runtime_error);
  const std::string junk = ::testing::TempDir() + "/junk.pcap";
  {
    std::FILE* f = std::fopen(junk.c_str(), "wb");
    std::fputs("not a pcap at all", f);
    std::fclose(f);
  }
  EXPECT_THROW(PcapReader{junk}, std::runtime_error);
}

TEST(Pcap, PacedReplayFollowsTheRecording) {
  RAMP_REQUIRE_SHARED("data/lidar/nebula_vlp32_from_db3.pcap");
  // 379 packets over 0.50 s; at rate 5 the replay takes ~0.1 s.
  const auto path = shared_path("data/lidar/nebula_vlp32_from_db3.pcap").string();
  PcapSource fast(path, 0.0), paced(path, 5.0);
  Datagram d;
  auto run = [&](PcapSource& s) {
    const auto t0 = std::chrono::steady_clock::now();
    int n = 0;
    while (s.next(d) == PacketSource::Status::kPacket) ++n;
    EXPECT_EQ(n, 379);
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  const double t_fast = run(fast), t_paced = run(paced);
  EXPECT_LT(t_fast, 0.09);
  EXPECT_GT(t_paced, 0.09);
  EXPECT_LT(t_paced, 1.0);
}

}  // namespace
}  // namespace ramp::hal
