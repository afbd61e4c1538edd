// A CAN transport: SocketCAN raw or a UNIX SOCK_SEQPACKET socket carrying
// struct can_frame records. Both non-blocking; send/receive/reopen are
// noexcept, allocation-free and meant for the control thread. Construction
// throws (except the lazy variant, which starts closed and reconnects).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "ramp/hal/can/can_counters.hpp"
#include "ramp/hal/can/can_frame.hpp"
#include "ramp/hal/can/can_params.hpp"

namespace ramp::hal {

enum class CanIo { kOk, kWouldBlock, kError, kClosed };

class CanTransport {
 public:
  virtual ~CanTransport() = default;
  virtual CanIo send(const CanFrame& f) noexcept = 0;
  // kOk: `f` holds a data frame. Error frames are counted, not returned.
  virtual CanIo receive(CanFrame& f) noexcept = 0;
  virtual const CanTransportCounters& counters() const noexcept = 0;
  // True after a bus-off error frame until a frame is received again.
  virtual bool bus_off() const noexcept { return false; }
  // Link recovery: closes and opens the link again (same interface / path).
  // Allocation-free; false if it cannot (still down, or not reopenable).
  virtual bool reopen() noexcept { return false; }
  virtual bool is_open() const noexcept { return true; }
};

// A transport over an already connected SOCK_SEQPACKET (or SOCK_RAW CAN) fd.
// It takes ownership of the fd.
class FdCanTransport : public CanTransport {
 public:
  // How to open the link again after it died (reopen()).
  enum class Endpoint : std::uint8_t { kNone, kSeqpacket, kSocketCan };
  explicit FdCanTransport(int fd, Endpoint endpoint = Endpoint::kNone, std::string name = {});
  ~FdCanTransport() override;
  FdCanTransport(const FdCanTransport&) = delete;
  FdCanTransport& operator=(const FdCanTransport&) = delete;
  CanIo send(const CanFrame& f) noexcept override;
  CanIo receive(CanFrame& f) noexcept override;
  const CanTransportCounters& counters() const noexcept override { return counters_; }
  bool bus_off() const noexcept override { return bus_off_; }
  bool reopen() noexcept override;
  bool is_open() const noexcept override { return fd_ >= 0; }
  int fd() const noexcept { return fd_; }

 private:
  int fd_;
  Endpoint endpoint_;
  std::string name_;  // path or interface, kept for reopen()
  bool bus_off_ = false;
  CanTransportCounters counters_;
};

// Connects to a seqpacket CAN endpoint at `path` (the simulator, a bench).
std::unique_ptr<FdCanTransport> connect_seqpacket(const std::string& path);
// Listens at `path` and accepts one peer (the fake controller's side); the
// listening socket is closed once the peer connected. Blocks up to timeout_s.
std::unique_ptr<FdCanTransport> accept_seqpacket(const std::string& path, double timeout_s);
// A connected pair (tests).
void seqpacket_pair(std::unique_ptr<FdCanTransport>& a, std::unique_ptr<FdCanTransport>& b);
// SocketCAN CAN_RAW on `interface`, error frames enabled. Throws
// std::system_error (EAFNOSUPPORT where the kernel has no AF_CAN).
std::unique_ptr<FdCanTransport> open_socketcan(const std::string& interface);
// By params.transport.
std::unique_ptr<CanTransport> make_can_transport(const CanParams& params);
// By params.transport, but never fails for a missing peer / interface: the
// transport then starts closed and the driver's recovery reopens it (start-up
// without the drives waits instead of failing). Throws only for bad params.
std::unique_ptr<FdCanTransport> make_reconnecting_can_transport(const CanParams& params);

}  // namespace ramp::hal
