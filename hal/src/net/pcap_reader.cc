#include "ramp/hal/net/pcap_reader.hpp"

#include <arpa/inet.h>
#include <pcap/pcap.h>

#include <cstring>
#include <stdexcept>

namespace ramp::hal {
namespace {

constexpr int kLinkNull = 0;      // DLT_NULL: 4-byte family
constexpr int kLinkEthernet = 1;  // DLT_EN10MB
constexpr int kLinkRaw = 101;     // LINKTYPE_RAW
constexpr int kLinkRawAlt1 = 12;  // DLT_RAW on some systems
constexpr int kLinkRawAlt2 = 14;
constexpr int kLinkLinuxSll = 113;   // Linux cooked v1
constexpr int kLinkLinuxSll2 = 276;  // Linux cooked v2

std::uint16_t be16(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] << 8 | p[1]); }
std::uint32_t be32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) << 24 | static_cast<std::uint32_t>(p[1]) << 16 |
         static_cast<std::uint32_t>(p[2]) << 8 | p[3];
}

}  // namespace

bool parse_ipv4(const char* text, std::uint32_t& out) noexcept {
  in_addr a{};
  if (text == nullptr || inet_pton(AF_INET, text, &a) != 1) return false;
  out = ntohl(a.s_addr);
  return true;
}

struct PcapReader::Handle {
  pcap_t* p = nullptr;
  ~Handle() {
    if (p != nullptr) pcap_close(p);
  }
};

PcapReader::PcapReader(const std::string& path) : handle_(std::make_unique<Handle>()) {
  char err[PCAP_ERRBUF_SIZE] = {};
  handle_->p = pcap_open_offline(path.c_str(), err);
  if (handle_->p == nullptr) throw std::runtime_error("pcap: " + path + ": " + err);
  link_type_ = pcap_datalink(handle_->p);
}

PcapReader::PcapReader(std::FILE* stream) : handle_(std::make_unique<Handle>()) {
  char err[PCAP_ERRBUF_SIZE] = {};
  handle_->p = stream != nullptr ? pcap_fopen_offline(stream, err) : nullptr;
  if (handle_->p == nullptr) {
    if (stream != nullptr) std::fclose(stream);
    throw std::runtime_error(std::string("pcap: ") + err);
  }
  link_type_ = pcap_datalink(handle_->p);
}

PcapReader::~PcapReader() = default;

PcapReader::Next PcapReader::next(Datagram& out) noexcept {
  for (;;) {
    pcap_pkthdr* hdr = nullptr;
    const u_char* bytes = nullptr;
    const int rc = pcap_next_ex(handle_->p, &hdr, &bytes);
    if (rc == PCAP_ERROR_BREAK) return Next::kEnd;
    if (rc != 1) {
      error_ = pcap_geterr(handle_->p);
      return Next::kError;
    }
    ++counters_.frames;
    const double stamp = hdr->ts.tv_sec + hdr->ts.tv_usec * 1e-6;
    if (parse_frame(bytes, hdr->caplen, stamp, out)) {
      ++counters_.datagrams;
      return Next::kDatagram;
    }
  }
}

bool PcapReader::parse_frame(const std::uint8_t* f, std::size_t n, double stamp_s,
                             Datagram& out) noexcept {
  std::size_t off = 0;
  std::uint16_t ethertype = 0x0800;
  switch (link_type_) {
    case kLinkEthernet:
      if (n < 14) return ++counters_.truncated, false;
      ethertype = be16(f + 12);
      off = 14;
      while ((ethertype == 0x8100 || ethertype == 0x88A8) && n >= off + 4) {  // VLAN tags
        ethertype = be16(f + off + 2);
        off += 4;
      }
      break;
    case kLinkLinuxSll:
      if (n < 16) return ++counters_.truncated, false;
      ethertype = be16(f + 14);
      off = 16;
      break;
    case kLinkLinuxSll2:
      if (n < 20) return ++counters_.truncated, false;
      ethertype = be16(f);
      off = 20;
      break;
    case kLinkNull:
      if (n < 4) return ++counters_.truncated, false;
      off = 4;
      break;
    case kLinkRaw:
    case kLinkRawAlt1:
    case kLinkRawAlt2:
      break;
    default:
      return ++counters_.not_udp, false;
  }
  if (ethertype != 0x0800) return ++counters_.not_udp, false;
  if (n < off + 20) return ++counters_.truncated, false;
  const std::uint8_t* ip = f + off;
  if ((ip[0] >> 4) != 4) return ++counters_.not_udp, false;
  const std::size_t ihl = (ip[0] & 0x0F) * 4u;
  if (ihl < 20 || n < off + ihl) return ++counters_.truncated, false;
  const std::size_t avail = n - off;
  std::size_t total = be16(ip + 2);
  if (total < ihl) return ++counters_.truncated, false;
  if (total > avail) {
    // Some recorders write an IP total length past the frame (extra/
    // lidarutils: 1234 vs a 512 B UDP datagram): trust what was captured.
    ++counters_.length_mismatch;
    total = avail;
  }
  const std::uint8_t proto = ip[9];
  const std::uint32_t src = be32(ip + 12), dst = be32(ip + 16);
  const std::uint16_t frag = be16(ip + 6);
  const bool more = (frag & 0x2000) != 0;
  const std::size_t frag_off = (frag & 0x1FFFu) * 8u;
  const std::uint8_t* l4 = ip + ihl;
  std::size_t l4_size = total - ihl;
  if (more || frag_off != 0) {
    ++counters_.fragments;
    std::size_t whole = 0;
    const std::uint8_t* p =
        reassembler_.add(src, dst, be16(ip + 4), proto, frag_off, more, l4, l4_size, whole);
    if (p == nullptr) return false;
    ++counters_.reassembled;
    l4 = p;
    l4_size = whole;
  }
  if (proto != 17) return ++counters_.not_udp, false;
  if (l4_size < 8) return ++counters_.truncated, false;
  const std::size_t udp_len = be16(l4 + 4);
  if (udp_len < 8 || udp_len > l4_size) {
    if (udp_len < 8) return ++counters_.truncated, false;
    return ++counters_.truncated, false;
  }
  if (udp_len != l4_size) ++counters_.length_mismatch;
  out.payload = l4 + 8;
  out.size = udp_len - 8;
  out.src_ip = src;
  out.dst_ip = dst;
  out.src_port = be16(l4);
  out.dst_port = be16(l4 + 2);
  out.stamp_s = stamp_s;
  return true;
}

}  // namespace ramp::hal
