#include "app/sim/udp_packet_sink.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <string>
#include <system_error>

namespace ramp::sim {
namespace {

sockaddr_in loopback(std::uint16_t port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  return a;
}

sockaddr_in ipv4(const std::string& address, std::uint16_t port) {
  sockaddr_in a = loopback(port);
  if (inet_pton(AF_INET, address.c_str(), &a.sin_addr) != 1) {
    throw std::system_error(EINVAL, std::generic_category(),
                            "UDP: '" + address + "' is no IPv4 address");
  }
  return a;
}

}  // namespace

UdpPacketSink::UdpPacketSink(std::uint16_t port, const std::string& address) : port_(port) {
  const sockaddr_in a = ipv4(address, port_);
  fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::system_error(errno, std::generic_category(), "UDP socket");
  if (connect(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    const int e = errno;
    close(fd_);
    throw std::system_error(e, std::generic_category(), "UDP connect " + address);
  }
}

std::string UdpPacketSink::source_address() const {
  sockaddr_in a{};
  socklen_t len = sizeof a;
  char text[INET_ADDRSTRLEN] = {};
  if (getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len) != 0 ||
      inet_ntop(AF_INET, &a.sin_addr, text, sizeof text) == nullptr) {
    throw std::system_error(errno, std::generic_category(), "UDP getsockname");
  }
  return text;
}

UdpPacketSink::~UdpPacketSink() {
  if (fd_ >= 0) close(fd_);
}

void UdpPacketSink::on_packet(std::span<const std::uint8_t> bytes, double /*stamp_s*/) noexcept {
  if (muted_) {
    ++muted_count_;
    return;
  }
  // Connected UDP: a receiver that is not up yet shows as ECONNREFUSED.
  if (send(fd_, bytes.data(), bytes.size(), 0) == static_cast<ssize_t>(bytes.size())) {
    ++sent_;
  } else {
    ++failed_;
  }
}

std::uint16_t free_udp_port() {
  const int fd = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw std::system_error(errno, std::generic_category(), "UDP socket");
  sockaddr_in a = loopback(0);
  socklen_t len = sizeof a;
  if (bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0 ||
      getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0) {
    const int e = errno;
    close(fd);
    throw std::system_error(e, std::generic_category(), "UDP bind 127.0.0.1:0");
  }
  close(fd);
  return ntohs(a.sin_port);
}

}  // namespace ramp::sim
