// CpuDmaLatency: the request is written as 4 raw bytes and held open; a
// missing or unwritable file is a warning (best-effort) or SetupError (strict).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>

#include "ramp/rt/cpu_dma_latency.hpp"

namespace ramp::rt {
namespace {

std::string temp_path(const char* name) { return ::testing::TempDir() + "/" + name; }

TEST(CpuDmaLatency, WritesTheValueAndHoldsTheFileOpen) {
  const std::string path = temp_path("ramp-cpu-dma-latency");
  { std::ofstream(path, std::ios::trunc); }  // a regular file stands in for the device
  {
    CpuDmaLatency hold(0x01020304, SetupMode::kStrict, path);
    EXPECT_TRUE(hold.granted());
    EXPECT_EQ(hold.latency_us(), 0x01020304);
    EXPECT_TRUE(hold.warning().empty());
    std::ifstream in(path, std::ios::binary);
    std::int32_t v = 0;
    in.read(reinterpret_cast<char*>(&v), sizeof v);
    EXPECT_EQ(in.gcount(), 4);
    EXPECT_EQ(v, 0x01020304);
    CpuDmaLatency moved(std::move(hold));
    EXPECT_TRUE(moved.granted());
    EXPECT_FALSE(hold.granted());  // NOLINT: moved-from is released, not double-closed
  }
  ::unlink(path.c_str());
}

TEST(CpuDmaLatency, AbsentFileIsAWarningOrAStrictFailure) {
  const std::string path = temp_path("no-such-dir/cpu_dma_latency");
  CpuDmaLatency best(0, SetupMode::kBestEffort, path);
  EXPECT_FALSE(best.granted());
  EXPECT_NE(best.warning().find(path), std::string::npos) << best.warning();
  EXPECT_THROW(CpuDmaLatency(0, SetupMode::kStrict, path), SetupError);
  CpuDmaLatency off(0, SetupMode::kOff, path);
  EXPECT_FALSE(off.granted());
  EXPECT_TRUE(off.warning().empty());
}

TEST(CpuDmaLatency, UnwritableFileIsRefused) {
  // A directory cannot be opened for writing, even by root (unlike a 0400 file).
  const std::string dir = temp_path("ramp-cpu-dma-latency-dir");
  ::mkdir(dir.c_str(), 0700);
  CpuDmaLatency best(0, SetupMode::kBestEffort, dir);
  EXPECT_FALSE(best.granted());
  EXPECT_NE(best.warning().find(std::strerror(EISDIR)), std::string::npos) << best.warning();
  EXPECT_THROW(CpuDmaLatency(0, SetupMode::kStrict, dir), SetupError);
  ::rmdir(dir.c_str());
}

TEST(CpuDmaLatency, TheRealDeviceWhenThere) {
  // Granted as root on a machine with PM QoS; elsewhere a warning. Never a crash.
  CpuDmaLatency hold(0, SetupMode::kBestEffort);
  if (!hold.granted()) GTEST_SKIP() << hold.warning();
  SUCCEED();
}

}  // namespace
}  // namespace ramp::rt
