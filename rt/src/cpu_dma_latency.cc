#include "ramp/rt/cpu_dma_latency.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace ramp::rt {

CpuDmaLatency::CpuDmaLatency(std::int32_t latency_us, SetupMode mode, std::string path)
    : latency_us_(latency_us) {
  if (mode == SetupMode::kOff) return;
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  int err = errno;
  // The kernel takes the value as 4 raw bytes (or a hex string); raw is
  // what cyclictest writes.
  if (fd >= 0 && ::write(fd, &latency_us, sizeof latency_us) == sizeof latency_us) {
    fd_ = fd;
    return;
  }
  if (fd >= 0) {
    err = errno;
    ::close(fd);
  }
  warning_ = "CPU wake-up latency request (" + path + " = " + std::to_string(latency_us) +
             " us): " + std::strerror(err);
  if (mode == SetupMode::kStrict) throw SetupError("real-time set-up (strict): " + warning_);
  std::fprintf(stderr, "ramp: warning: %s; continuing without it (use --rt strict to fail)\n",
               warning_.c_str());
}

CpuDmaLatency::CpuDmaLatency(CpuDmaLatency&& o) noexcept
    : fd_(o.fd_), latency_us_(o.latency_us_), warning_(std::move(o.warning_)) {
  o.fd_ = -1;
}

CpuDmaLatency::~CpuDmaLatency() {
  if (fd_ >= 0) ::close(fd_);  // drops the request
}

}  // namespace ramp::rt
