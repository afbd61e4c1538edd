// Keeps the CPUs out of deep idle states while held, as cyclictest does: a
// PM QoS request through /dev/cpu_dma_latency (write an int32 latency in us,
// keep the file open; the kernel drops the request when it is closed).
// On a virtual machine, waking an idle vCPU dominates a cyclic loop's wake-up
// lateness, and holding the request at 0 cuts its tail several-fold
// (docs/results/benchmarks.md "Idle states").
//
// Configuration time only (constructor may print and throw). Best-effort: a
// missing or unwritable file is one warning and granted() == false; strict:
// SetupError. kOff: nothing is opened.
#pragma once

#include <cstdint>
#include <string>

#include "ramp/rt/thread_setup.hpp"

namespace ramp::rt {

class CpuDmaLatency {
 public:
  static constexpr const char* kDefaultPath = "/dev/cpu_dma_latency";

  CpuDmaLatency(std::int32_t latency_us, SetupMode mode, std::string path = kDefaultPath);
  ~CpuDmaLatency();
  CpuDmaLatency(CpuDmaLatency&& o) noexcept;
  CpuDmaLatency& operator=(CpuDmaLatency&&) = delete;
  CpuDmaLatency(const CpuDmaLatency&) = delete;
  CpuDmaLatency& operator=(const CpuDmaLatency&) = delete;

  // The request is in force (the file is open and took the value).
  [[nodiscard]] bool granted() const noexcept { return fd_ >= 0; }
  [[nodiscard]] std::int32_t latency_us() const noexcept { return latency_us_; }
  // Why it was not granted ("" when granted or off).
  [[nodiscard]] const std::string& warning() const noexcept { return warning_; }

 private:
  int fd_ = -1;
  std::int32_t latency_us_;
  std::string warning_;
};

}  // namespace ramp::rt
