// hal benchmarks: decode throughput (points/s, single thread) per model on
// the real captures, and UDP loopback receive of a VLP-32C stream at 10x
// the sensor's packet rate (counts lost packets).
#include <arpa/inet.h>
#include <benchmark/benchmark.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <thread>
#include <vector>

#include "loopback_driver.hpp"
#include "ramp/hal/lidar/lidar_driver.hpp"
#include "ramp/hal/lidar/ouster_decoder.hpp"
#include "ramp/hal/lidar/velodyne_decoder.hpp"
#include "ramp/hal/net/pcap_reader.hpp"
#include "ramp/hal/net/udp_receiver.hpp"

namespace {

using namespace ramp::hal;

std::string lidar(const char* f) { return std::string(RAMP_SHARED_DIR) + "/data/lidar/" + f; }

std::vector<std::vector<std::uint8_t>> load(const std::string& path, int port) {
  std::vector<std::vector<std::uint8_t>> out;
  if (!std::filesystem::exists(path)) return out;
  PcapReader r(path);
  Datagram d;
  while (r.next(d) == PcapReader::Next::kDatagram) {
    if (d.dst_port == port) out.emplace_back(d.payload, d.payload + d.size);
  }
  return out;
}

template <class Decoder>
void run_decode(benchmark::State& state, Decoder& dec,
                const std::vector<std::vector<std::uint8_t>>& pkts) {
  if (pkts.empty()) {
    state.SkipWithError("shared capture absent");
    return;
  }
  const std::uint64_t points0 = dec.counters().points;
  std::size_t packets = 0;
  for (auto _ : state) {
    for (const auto& p : pkts) {
      dec.decode(p.data(), p.size(), 0.0);
      if (dec.assembler().scan_ready()) dec.assembler().take_scan();
      if (dec.assembler().slice_ready()) dec.assembler().take_slice();
      ++packets;
    }
    benchmark::ClobberMemory();
  }
  const double points = static_cast<double>(dec.counters().points - points0);
  state.counters["points_per_s"] = benchmark::Counter(points, benchmark::Counter::kIsRate);
  state.counters["packets_per_s"] =
      benchmark::Counter(static_cast<double>(packets), benchmark::Counter::kIsRate);
}

void velodyne(benchmark::State& state, LidarModel model, const char* file, double min_m) {
  LidarParams p;
  p.model = model;
  p.min_range_m = min_m;
  p.max_range_m = 300.0;
  VelodyneDecoder dec(p, builtin_calibration(model));
  run_decode(state, dec, load(lidar(file), 2368));
}

void BM_DecodeVlp16Dual(benchmark::State& s) {
  velodyne(s, LidarModel::kVlp16, "nebula_vlp16_from_db3.pcap", 0.3);
}
void BM_DecodeVlp16Strongest(benchmark::State& s) {
  velodyne(s, LidarModel::kVlp16, "mrpt_sample_velodyne_vlp16_gps.pcap", 0.3);
}
void BM_DecodeVlp32c(benchmark::State& s) {
  velodyne(s, LidarModel::kVlp32c, "nebula_vlp32_from_db3.pcap", 0.4);
}
void BM_DecodeHdl32e(benchmark::State& s) {
  velodyne(s, LidarModel::kHdl32e, "mrpt_sample_velodyne_hdl32.pcap", 0.3);
}

void ouster(benchmark::State& state, const char* pcap, const char* json) {
  if (!std::filesystem::exists(lidar(json))) {
    state.SkipWithError("shared capture absent");
    return;
  }
  LidarParams p;
  p.model = LidarModel::kOuster;
  p.min_range_m = 0.0;
  p.max_range_m = 500.0;
  OusterDecoder dec(p, load_ouster_metadata(lidar(json)));
  auto pkts = load(lidar(pcap), 7502);
  // One frame in the capture: rewrite frame ids so each pass is a new frame.
  std::uint16_t fid = 0;
  const bool legacy = dec.layout().profile == ouster::Profile::kLegacy;
  const std::uint64_t points0 = dec.counters().points;
  for (auto _ : state) {
    ++fid;
    state.PauseTiming();
    for (auto& pk : pkts) {
      if (legacy) {
        for (int c = 0; c < 16; ++c)
          std::memcpy(pk.data() + c * dec.layout().column_bytes() + 10, &fid, 2);
      } else {
        std::memcpy(pk.data() + 2, &fid, 2);
      }
    }
    state.ResumeTiming();
    for (const auto& pk : pkts) dec.decode(pk.data(), pk.size(), 0.0);
    if (dec.assembler().scan_ready()) dec.assembler().take_scan();
  }
  state.counters["points_per_s"] = benchmark::Counter(
      static_cast<double>(dec.counters().points - points0), benchmark::Counter::kIsRate);
}
void BM_DecodeOusterLegacy32(benchmark::State& s) {
  ouster(s, "ouster_OS-1-32-G_v2.1.1_1024x10_legacy.pcap",
         "ouster_OS-1-32-G_v2.1.1_1024x10_legacy.json");
}
void BM_DecodeOusterRng19_128(benchmark::State& s) {
  ouster(s, "ouster_OS-2-128-U1_v2.3.0_1024x10_RNG19.pcap",
         "ouster_OS-2-128-U1_v2.3.0_1024x10_RNG19.json");
}

// VLP-32C: one packet per 12 x 55.296 us = 663.552 us (1507 packets/s);
// 10x is one packet every 66.4 us, ~15,070 packets/s, for 2 s per iteration.
void BM_UdpLoopbackVlp32c10x(benchmark::State& state) {
  auto pkts = load(lidar("nebula_vlp32_from_db3.pcap"), 2368);
  if (pkts.empty()) {
    state.SkipWithError("shared capture absent");
    return;
  }
  const long period_ns = 663552 / 10;
  const int total = static_cast<int>(2e9 / period_ns);
  std::uint64_t sent_all = 0, received_all = 0, drops_all = 0;
  for (auto _ : state) {
    auto loop = ramp::test::make_loopback_vlp32c_driver(/*poll_timeout_ms=*/300);
    const int port = loop.port;
    LidarDriver& driver = *loop.driver;
    std::atomic<int> sent{0};
    std::thread tx([&] {
      const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
      sockaddr_in a{};
      a.sin_family = AF_INET;
      a.sin_port = htons(static_cast<std::uint16_t>(port));
      a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
      timespec next{};
      clock_gettime(CLOCK_MONOTONIC, &next);
      for (int i = 0; i < total; ++i) {
        const auto& pk = pkts[i % pkts.size()];
        if (::sendto(fd, pk.data(), pk.size(), 0, reinterpret_cast<sockaddr*>(&a), sizeof a) > 0)
          ++sent;
        next.tv_nsec += period_ns;
        if (next.tv_nsec >= 1000000000L) {
          next.tv_nsec -= 1000000000L;
          ++next.tv_sec;
        }
        clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
      }
      ::close(fd);
    });
    struct : LidarConsumer {
    } sink;
    int idle = 0;
    while (idle < 1) {
      if (driver.poll(sink, 64) == LidarDriver::Poll::kIdle) ++idle;
    }
    tx.join();
    sent_all += sent.load();
    received_all += driver.source_counters().datagrams;
    drops_all += driver.source_counters().kernel_drops;
  }
  state.counters["sent"] = static_cast<double>(sent_all);
  state.counters["received"] = static_cast<double>(received_all);
  state.counters["lost"] = static_cast<double>(sent_all - received_all);
  state.counters["kernel_drops"] = static_cast<double>(drops_all);
  state.counters["packets_per_s_target"] = 1e9 / period_ns;
}

}  // namespace

BENCHMARK(BM_DecodeVlp16Dual);
BENCHMARK(BM_DecodeVlp16Strongest);
BENCHMARK(BM_DecodeVlp32c);
BENCHMARK(BM_DecodeHdl32e);
BENCHMARK(BM_DecodeOusterLegacy32);
BENCHMARK(BM_DecodeOusterRng19_128);
BENCHMARK(BM_UdpLoopbackVlp32c10x)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
