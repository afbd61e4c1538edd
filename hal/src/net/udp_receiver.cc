#include "ramp/hal/net/udp_receiver.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <system_error>

namespace ramp::hal {

UdpReceiver::UdpReceiver(const UdpReceiverConfig& c)
    : batch_(c.batch > 0 ? c.batch : 1),
      buffer_bytes_(c.buffer_bytes),
      timeout_ms_(c.poll_timeout_ms) {
  in_addr bind_addr{};
  if (inet_pton(AF_INET, c.bind_address.c_str(), &bind_addr) != 1) {
    throw std::invalid_argument("udp: bad bind_address " + c.bind_address);
  }
  for (int port : c.ports) {
    if (port < 0 || port > 65535) throw std::invalid_argument("udp: bad port");
    const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (fd < 0) throw std::system_error(errno, std::generic_category(), "udp: socket");
    fds_.push_back(fd);
    // No SO_REUSEADDR: on Linux it lets a second UDP socket bind the same
    // port and silently take part of the stream; UDP has no TIME_WAIT to skip.
    const int one = 1;
    // The anchors' users lose packets at the default ~200 kB; FORCE needs
    // CAP_NET_ADMIN, the plain option is capped by net.core.rmem_max.
    int want = c.receive_buffer_bytes;
    if (setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &want, sizeof want) != 0) {
      setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &want, sizeof want);
    }
    int got = 0;
    socklen_t len = sizeof got;
    getsockopt(fd, SOL_SOCKET, SO_RCVBUF, &got, &len);
    granted_rcvbuf_ = got;
    setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one);
    setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr = bind_addr;
    if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      const int e = errno;
      for (int f : fds_) ::close(f);
      throw std::system_error(e, std::generic_category(),
                              "udp: bind " + c.bind_address + ":" + std::to_string(port));
    }
    sockaddr_in bound{};
    socklen_t bl = sizeof bound;
    getsockname(fd, reinterpret_cast<sockaddr*>(&bound), &bl);
    local_ports_.push_back(ntohs(bound.sin_port));
  }
  if (fds_.empty()) throw std::invalid_argument("udp: no ports");
  control_bytes_ = CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t)) + 64;
  storage_.resize(static_cast<std::size_t>(batch_) * buffer_bytes_);
  msgs_.resize(batch_);
  iovs_.resize(batch_);
  addrs_.resize(batch_);
  controls_.resize(static_cast<std::size_t>(batch_) * control_bytes_);
  last_ovfl_.assign(fds_.size(), 0);
}

UdpReceiver::~UdpReceiver() {
  for (int fd : fds_) ::close(fd);
}

std::string UdpReceiver::error() const {
  return last_errno_ != 0 ? std::strerror(last_errno_) : "";
}

int UdpReceiver::bound_port(std::size_t i) const noexcept {
  return i < local_ports_.size() ? local_ports_[i] : 0;
}

bool UdpReceiver::fill(std::size_t s) noexcept {
  for (int i = 0; i < batch_; ++i) {
    iovs_[i] = {storage_.data() + static_cast<std::size_t>(i) * buffer_bytes_,
                static_cast<std::size_t>(buffer_bytes_)};
    msghdr& h = msgs_[i].msg_hdr;
    h.msg_name = &addrs_[i];
    h.msg_namelen = sizeof(sockaddr_storage);
    h.msg_iov = &iovs_[i];
    h.msg_iovlen = 1;
    h.msg_control = controls_.data() + static_cast<std::size_t>(i) * control_bytes_;
    h.msg_controllen = control_bytes_;
    h.msg_flags = 0;
    msgs_[i].msg_len = 0;
  }
  const int n =
      ::recvmmsg(fds_[s], msgs_.data(), static_cast<unsigned>(batch_), MSG_DONTWAIT, nullptr);
  if (n < 0) {
    if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) ++counters_.errors;
    return false;
  }
  if (n == 0) return false;
  ++counters_.batches;
  filled_ = n;
  cursor_ = 0;
  filled_socket_ = s;
  return true;
}

PacketSource::Status UdpReceiver::next(Datagram& out) noexcept {
  bool polled = false;
  for (;;) {
    while (cursor_ < filled_) {
      const mmsghdr& m = msgs_[cursor_];
      const int i = cursor_++;
      if ((m.msg_hdr.msg_flags & MSG_TRUNC) != 0) {
        ++counters_.truncated;
        continue;
      }
      out.payload = storage_.data() + static_cast<std::size_t>(i) * buffer_bytes_;
      out.size = m.msg_len;
      const auto* a = reinterpret_cast<const sockaddr_in*>(&addrs_[i]);
      out.src_ip = ntohl(a->sin_addr.s_addr);
      out.src_port = ntohs(a->sin_port);
      out.dst_ip = 0;
      out.dst_port = static_cast<std::uint16_t>(local_ports_[filled_socket_]);
      out.stamp_s = 0.0;
      bool stamped = false;
      for (cmsghdr* c = CMSG_FIRSTHDR(&m.msg_hdr); c != nullptr;
           c = CMSG_NXTHDR(const_cast<msghdr*>(&m.msg_hdr), c)) {
        if (c->cmsg_level != SOL_SOCKET) continue;
        if (c->cmsg_type == SCM_TIMESTAMPNS) {
          timespec ts;
          std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
          out.stamp_s = ts.tv_sec + ts.tv_nsec * 1e-9;
          stamped = true;
        } else if (c->cmsg_type == SO_RXQ_OVFL) {
          std::uint32_t drops;
          std::memcpy(&drops, CMSG_DATA(c), sizeof drops);
          // Cumulative per socket since it was opened.
          counters_.kernel_drops += drops - last_ovfl_[filled_socket_];
          last_ovfl_[filled_socket_] = drops;
        }
      }
      if (!stamped) {
        timespec ts{};
        clock_gettime(CLOCK_REALTIME, &ts);
        out.stamp_s = ts.tv_sec + ts.tv_nsec * 1e-9;
      }
      ++counters_.datagrams;
      return Status::kPacket;
    }
    filled_ = cursor_ = 0;
    // Round-robin over the sockets so position packets are never starved.
    for (std::size_t k = 0; k < fds_.size(); ++k) {
      const std::size_t s = (next_socket_ + k) % fds_.size();
      if (fill(s)) {
        next_socket_ = (s + 1) % fds_.size();
        break;
      }
    }
    if (filled_ > 0) continue;
    if (polled) break;  // woke up but nothing to read (spurious / raced): idle
    polled = true;
    pollfd pfds[4];
    const std::size_t nf = fds_.size() < 4 ? fds_.size() : 4;
    for (std::size_t k = 0; k < nf; ++k) pfds[k] = {fds_[k], POLLIN, 0};
    const int r = ::poll(pfds, nf, timeout_ms_);
    if (r < 0 && errno != EINTR) {
      ++counters_.errors;
      last_errno_ = errno;
      return Status::kError;
    }
    if (r <= 0) break;
  }
  ++counters_.idle_polls;
  return Status::kIdle;
}

}  // namespace ramp::hal
