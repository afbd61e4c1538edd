#include "ramp/rt/mapped_ring.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace ramp::rt {
namespace {

constexpr std::uint32_t kRingVersion = 1;

std::size_t slot_bytes_for(std::size_t record_bytes) noexcept {
  return 8 + (record_bytes + 7) / 8 * 8;
}

std::int64_t clock_ns(clockid_t id) noexcept {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// The header's `appended` and every slot tag are 8-byte aligned words of
// the shared mapping, written and read as atomics.
std::atomic_ref<std::uint64_t> word(unsigned char* p) noexcept {
  return std::atomic_ref<std::uint64_t>(*reinterpret_cast<std::uint64_t*>(p));
}

}  // namespace

const char* ring_open_status_name(RingOpenStatus s) noexcept {
  switch (s) {
    case RingOpenStatus::kOk:
      return "ok";
    case RingOpenStatus::kOff:
      return "off";
    case RingOpenStatus::kBadLayout:
      return "bad layout";
    case RingOpenStatus::kCannotOpen:
      return "cannot open";
    case RingOpenStatus::kNoSpace:
      return "no space";
    case RingOpenStatus::kCannotMap:
      return "cannot map";
  }
  return "?";
}

MappedRingWriter::~MappedRingWriter() { close(); }

void MappedRingWriter::close() noexcept {
  if (base_ != nullptr) {
    msync(base_, map_bytes_, MS_ASYNC);
    munmap(base_, map_bytes_);
  }
  if (fd_ >= 0) ::close(fd_);
  base_ = nullptr;
  fd_ = -1;
}

RingOpenStatus MappedRingWriter::open(const std::string& path, std::size_t record_bytes,
                                      std::uint64_t capacity, const std::string& schema,
                                      std::string& error) noexcept {
  close();
  if (path.empty()) return RingOpenStatus::kOff;
  if (record_bytes == 0 || capacity == 0 ||
      sizeof(RingHeader) + schema.size() + 1 > kRingHeaderBytes) {
    error = "record of " + std::to_string(record_bytes) + " bytes, " + std::to_string(capacity) +
            " slots, schema of " + std::to_string(schema.size()) + " bytes";
    return RingOpenStatus::kBadLayout;
  }
  const std::size_t slot = slot_bytes_for(record_bytes);
  const std::size_t bytes = kRingHeaderBytes + slot * capacity;
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    error = std::strerror(errno);
    return RingOpenStatus::kCannotOpen;
  }
  // posix_fallocate returns the error instead of setting errno.
  if (const int rc = posix_fallocate(fd_, 0, static_cast<off_t>(bytes)); rc != 0) {
    error = std::strerror(rc);
    close();
    return RingOpenStatus::kNoSpace;
  }
  void* m = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, 0);
  if (m == MAP_FAILED) {
    error = std::strerror(errno);
    close();
    return RingOpenStatus::kCannotMap;
  }
  base_ = static_cast<unsigned char*>(m);
  map_bytes_ = bytes;
  record_bytes_ = record_bytes;
  slot_bytes_ = slot;
  capacity_ = capacity;
  next_ = 0;
  RingHeader h{};
  std::memcpy(h.magic, kRingMagic, sizeof h.magic);
  h.version = kRingVersion;
  h.header_bytes = kRingHeaderBytes;
  h.record_bytes = static_cast<std::uint32_t>(record_bytes);
  h.slot_bytes = static_cast<std::uint32_t>(slot);
  h.capacity = capacity;
  h.wall_minus_mono_ns = clock_ns(CLOCK_REALTIME) - clock_ns(CLOCK_MONOTONIC);
  h.schema_bytes = static_cast<std::uint32_t>(schema.size());
  std::memcpy(base_, &h, sizeof h);
  std::memcpy(base_ + sizeof h, schema.c_str(), schema.size() + 1);
  // Touch every page now (fallocate'd pages read as zero tags): the first
  // lap of the ring then takes no page fault on the control path.
  for (std::size_t off = kRingHeaderBytes; off < bytes; off += 4096) base_[off] = 0;
  return RingOpenStatus::kOk;
}

void MappedRingWriter::append(const void* record) noexcept {
  if (base_ == nullptr) return;
  unsigned char* s = base_ + kRingHeaderBytes + (next_ % capacity_) * slot_bytes_;
  word(s).store(0, std::memory_order_relaxed);
  std::atomic_thread_fence(std::memory_order_release);
  std::memcpy(s + 8, record, record_bytes_);
  word(s).store(next_ + 1, std::memory_order_release);
  ++next_;
  word(base_ + offsetof(RingHeader, appended)).store(next_, std::memory_order_release);
}

std::uint64_t MappedRingWriter::appended() const noexcept { return next_; }

RingContents read_ring_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open the recorder file");
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                         std::istreambuf_iterator<char>());
  RingContents c;
  const auto bad = [&path](const std::string& what) {
    return std::runtime_error(path + ": not a ramp recorder file (" + what + ")");
  };
  if (bytes.size() < kRingHeaderBytes) throw bad("shorter than its header");
  std::memcpy(&c.header, bytes.data(), sizeof c.header);
  const RingHeader& h = c.header;
  if (std::memcmp(h.magic, kRingMagic, sizeof h.magic) != 0) throw bad("wrong magic");
  if (h.version != kRingVersion) throw bad("version " + std::to_string(h.version));
  if (h.header_bytes != kRingHeaderBytes || h.slot_bytes != slot_bytes_for(h.record_bytes) ||
      h.capacity == 0 || sizeof h + h.schema_bytes + 1 > kRingHeaderBytes) {
    throw bad("inconsistent header");
  }
  if (bytes.size() < kRingHeaderBytes + h.slot_bytes * h.capacity) throw bad("truncated");
  c.schema.assign(reinterpret_cast<const char*>(bytes.data() + sizeof h), h.schema_bytes);
  // Slots hold seq + 1 of their record; the newest `capacity` seqs are the
  // ring's contents, oldest first. A writer killed between a slot's tag and
  // the header's count left the newest tag ahead of the count.
  std::uint64_t appended = h.appended;
  for (std::uint64_t i = 0; i < h.capacity; ++i) {
    std::uint64_t tag = 0;
    std::memcpy(&tag, bytes.data() + kRingHeaderBytes + i * h.slot_bytes, sizeof tag);
    if (tag > appended && tag % h.capacity == (i + 1) % h.capacity) appended = tag;
  }
  c.header.appended = appended;
  const std::uint64_t n = std::min<std::uint64_t>(appended, h.capacity);
  const std::uint64_t first = appended - n;
  for (std::uint64_t seq = first; seq < appended; ++seq) {
    const unsigned char* s = bytes.data() + kRingHeaderBytes + (seq % h.capacity) * h.slot_bytes;
    std::uint64_t tag = 0;
    std::memcpy(&tag, s, sizeof tag);
    if (tag != seq + 1) {
      ++c.torn;
      continue;
    }
    c.records.emplace_back(s + 8, s + 8 + h.record_bytes);
  }
  return c;
}

}  // namespace ramp::rt
