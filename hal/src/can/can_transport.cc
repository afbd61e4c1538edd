#include "ramp/hal/can/can_transport.hpp"

#include <fcntl.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>

namespace ramp::hal {
namespace {

[[noreturn]] void fail(const std::string& what) {
  throw std::system_error(errno, std::generic_category(), what);
}

sockaddr_un unix_address(const std::string& path) {
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  if (path.size() >= sizeof a.sun_path) throw std::invalid_argument("can: socket path too long");
  std::memcpy(a.sun_path, path.c_str(), path.size() + 1);
  return a;
}

// The opening steps without exceptions or allocation, for reopen() on the
// control thread: -1 with errno set on failure.
int close_keep_errno(int fd) noexcept {
  const int e = errno;
  ::close(fd);
  errno = e;
  return -1;
}

int open_seqpacket_fd(const char* path) noexcept {
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  const std::size_t n = std::strlen(path);
  if (n >= sizeof a.sun_path) {
    errno = ENAMETOOLONG;
    return -1;
  }
  std::memcpy(a.sun_path, path, n + 1);
  const int fd = ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0);
  if (fd < 0) return -1;
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    return close_keep_errno(fd);
  }
  return fd;
}

int open_socketcan_fd(const char* interface) noexcept {
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) return -1;
  ifreq ifr{};
  const std::size_t n = std::strlen(interface);
  if (n >= sizeof ifr.ifr_name) {
    ::close(fd);
    errno = ENAMETOOLONG;
    return -1;
  }
  std::memcpy(ifr.ifr_name, interface, n + 1);
  if (::ioctl(fd, SIOCGIFINDEX, &ifr) != 0) return close_keep_errno(fd);
  // Error frames (bus-off, controller problems) come in as frames with
  // CAN_ERR_FLAG; the transport counts them.
  const can_err_mask_t mask = CAN_ERR_MASK;
  setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, sizeof mask);
  sockaddr_can a{};
  a.can_family = AF_CAN;
  a.can_ifindex = ifr.ifr_ifindex;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) return close_keep_errno(fd);
  return fd;
}

void set_nonblocking(int fd) noexcept {
  if (fd < 0) return;
  const int flags = fcntl(fd, F_GETFL, 0);
  fcntl(fd, F_SETFL, flags | O_NONBLOCK);
}

}  // namespace

FdCanTransport::FdCanTransport(int fd, Endpoint endpoint, std::string name)
    : fd_(fd), endpoint_(endpoint), name_(std::move(name)) {
  set_nonblocking(fd_);
}

FdCanTransport::~FdCanTransport() {
  if (fd_ >= 0) ::close(fd_);
}

bool FdCanTransport::reopen() noexcept {
  if (endpoint_ == Endpoint::kNone) return false;
  if (fd_ >= 0) ::close(fd_);
  fd_ = endpoint_ == Endpoint::kSeqpacket ? open_seqpacket_fd(name_.c_str())
                                          : open_socketcan_fd(name_.c_str());
  if (fd_ < 0) {
    ++counters_.reopen_failures;
    return false;
  }
  set_nonblocking(fd_);
  bus_off_ = false;
  ++counters_.reopens;
  return true;
}

CanIo FdCanTransport::send(const CanFrame& f) noexcept {
  if (fd_ < 0) return CanIo::kClosed;
  const ssize_t n = ::send(fd_, &f, sizeof f, MSG_DONTWAIT | MSG_NOSIGNAL);
  if (n == static_cast<ssize_t>(sizeof f)) {
    ++counters_.sent;
    return CanIo::kOk;
  }
  if (n < 0 && (errno == ENOBUFS || errno == EAGAIN || errno == EWOULDBLOCK)) {
    // The controller's queue is full (bus busy, or off): drop, never block
    // the control loop; the next cycle sends a fresh command anyway.
    ++counters_.tx_dropped;
    return CanIo::kWouldBlock;
  }
  ++counters_.tx_errors;
  return (n < 0 && (errno == EPIPE || errno == ECONNRESET)) ? CanIo::kClosed : CanIo::kError;
}

CanIo FdCanTransport::receive(CanFrame& f) noexcept {
  if (fd_ < 0) return CanIo::kClosed;
  for (;;) {
    const ssize_t n = ::recv(fd_, &f, sizeof f, MSG_DONTWAIT);
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) return CanIo::kWouldBlock;
      if (errno == EINTR) continue;
      ++counters_.rx_errors;
      return CanIo::kError;
    }
    if (n == 0) return CanIo::kClosed;
    if (n != static_cast<ssize_t>(sizeof f) || f.can_dlc > 8) {
      ++counters_.rx_errors;
      continue;
    }
    if (is_error_frame(f)) {
      ++counters_.error_frames;
      if ((f.can_id & CAN_ERR_BUSOFF) != 0) {
        ++counters_.bus_off;
        bus_off_ = true;
      }
      if ((f.can_id & CAN_ERR_RESTARTED) != 0) bus_off_ = false;
      continue;
    }
    bus_off_ = false;
    ++counters_.received;
    return CanIo::kOk;
  }
}

std::unique_ptr<FdCanTransport> connect_seqpacket(const std::string& path) {
  if (path.size() >= sizeof(sockaddr_un{}.sun_path)) {
    throw std::invalid_argument("can: socket path too long");
  }
  const int fd = open_seqpacket_fd(path.c_str());
  if (fd < 0) fail("can: connect " + path);
  return std::make_unique<FdCanTransport>(fd, FdCanTransport::Endpoint::kSeqpacket, path);
}

std::unique_ptr<FdCanTransport> accept_seqpacket(const std::string& path, double timeout_s) {
  const int lfd = ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0);
  if (lfd < 0) fail("can: socket(AF_UNIX, SOCK_SEQPACKET)");
  ::unlink(path.c_str());
  const sockaddr_un a = unix_address(path);
  if (::bind(lfd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0 || ::listen(lfd, 1) != 0) {
    const int e = errno;
    ::close(lfd);
    errno = e;
    fail("can: listen " + path);
  }
  pollfd p{lfd, POLLIN, 0};
  if (::poll(&p, 1, static_cast<int>(timeout_s * 1000)) != 1) {
    ::close(lfd);
    errno = ETIMEDOUT;
    fail("can: no peer connected to " + path);
  }
  const int fd = ::accept4(lfd, nullptr, nullptr, SOCK_CLOEXEC);
  ::close(lfd);
  ::unlink(path.c_str());
  if (fd < 0) fail("can: accept " + path);
  return std::make_unique<FdCanTransport>(fd);
}

void seqpacket_pair(std::unique_ptr<FdCanTransport>& a, std::unique_ptr<FdCanTransport>& b) {
  int sv[2];
  if (::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, sv) != 0) fail("can: socketpair");
  a = std::make_unique<FdCanTransport>(sv[0]);
  b = std::make_unique<FdCanTransport>(sv[1]);
}

std::unique_ptr<FdCanTransport> open_socketcan(const std::string& interface) {
  const int fd = open_socketcan_fd(interface.c_str());
  if (fd < 0) {
    fail(errno == ENODEV ? "can: no interface " + interface : "can: open SocketCAN " + interface);
  }
  return std::make_unique<FdCanTransport>(fd, FdCanTransport::Endpoint::kSocketCan, interface);
}

std::unique_ptr<CanTransport> make_can_transport(const CanParams& params) {
  if (params.transport == CanTransportKind::kSocketCan) return open_socketcan(params.interface);
  return connect_seqpacket(params.socket_path);
}

std::unique_ptr<FdCanTransport> make_reconnecting_can_transport(const CanParams& params) {
  const bool socketcan = params.transport == CanTransportKind::kSocketCan;
  const std::string& name = socketcan ? params.interface : params.socket_path;
  if (name.size() >= (socketcan ? std::size_t{IFNAMSIZ} : sizeof(sockaddr_un{}.sun_path))) {
    throw std::invalid_argument("can: interface name or socket path too long");
  }
  auto t = std::make_unique<FdCanTransport>(
      -1, socketcan ? FdCanTransport::Endpoint::kSocketCan : FdCanTransport::Endpoint::kSeqpacket,
      name);
  t->reopen();  // closed if nobody is there yet: the driver retries with back-off
  return t;
}

}  // namespace ramp::hal
