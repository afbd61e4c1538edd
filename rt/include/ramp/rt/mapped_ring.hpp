// A ring of fixed-size records in a memory-mapped file: the store of a flight
// recorder. The writer copies each record into a slot of a MAP_SHARED
// mapping, so a record is in the kernel's page cache the moment append()
// returns and survives the process being killed (SIGKILL, a crash); the
// kernel writes it to disk on its own schedule (power loss keeps what it
// wrote back; closing the writer asks it to start).
//
// File layout (little-endian host order, one file per ring):
//   [0, kHeaderBytes)  RingHeader, then the schema text (NUL-terminated)
//   slots              capacity x (8-byte tag + record, padded to 8 bytes)
// A slot's tag is 0 while its record is being written and seq + 1 once it is
// whole, so a reader of a file whose writer died mid-copy skips that one slot.
// The file is fully allocated when opened (posix_fallocate): a full disk is
// found then, not as a SIGBUS in the control cycle.
//
// open() returns a status and never throws (a recorder that cannot open is
// reported, never fatal); append() is noexcept, lock-free, allocation- and
// syscall-free: real-time safe. One writer; readers are other processes
// (MappedRingReader) after or while it runs.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace ramp::rt {

inline constexpr char kRingMagic[8] = {'R', 'A', 'M', 'P', 'R', 'N', 'G', '1'};
inline constexpr std::size_t kRingHeaderBytes = 16384;

struct RingHeader {
  char magic[8];
  std::uint32_t version;
  std::uint32_t header_bytes;
  std::uint32_t record_bytes;       // what the writer's record is
  std::uint32_t slot_bytes;         // 8-byte tag + record, padded to 8
  std::uint64_t capacity;           // slots
  std::int64_t wall_minus_mono_ns;  // CLOCK_REALTIME - CLOCK_MONOTONIC at open
  std::uint64_t appended;           // records ever appended (the next seq)
  std::uint32_t schema_bytes;       // the schema text after this header
  std::uint32_t reserved;
};

enum class RingOpenStatus : std::uint8_t {
  kOk,
  kOff,         // no path given
  kBadLayout,   // record or schema too large, capacity 0
  kCannotOpen,  // open(2) failed: the path is not writable
  kNoSpace,     // posix_fallocate failed: the disk is full or quota reached
  kCannotMap,   // mmap failed
};
const char* ring_open_status_name(RingOpenStatus s) noexcept;

class MappedRingWriter {
 public:
  MappedRingWriter() noexcept = default;
  ~MappedRingWriter();
  MappedRingWriter(const MappedRingWriter&) = delete;
  MappedRingWriter& operator=(const MappedRingWriter&) = delete;

  // Creates or truncates `path` to hold `capacity` records of `record_bytes`
  // and the schema text. `error` gets the OS's reason on failure.
  RingOpenStatus open(const std::string& path, std::size_t record_bytes, std::uint64_t capacity,
                      const std::string& schema, std::string& error) noexcept;
  [[nodiscard]] bool is_open() const noexcept { return base_ != nullptr; }

  // Real-time safe. `record` points at record_bytes bytes.
  void append(const void* record) noexcept;
  [[nodiscard]] std::uint64_t appended() const noexcept;

 private:
  void close() noexcept;
  unsigned char* base_ = nullptr;
  std::size_t map_bytes_ = 0;
  std::size_t record_bytes_ = 0, slot_bytes_ = 0;
  std::uint64_t capacity_ = 0, next_ = 0;
  int fd_ = -1;
};

// Reads a ring file whole (a copy, so a live writer's ring can be read too).
// Throws std::runtime_error naming the file and what is wrong with it.
struct RingContents {
  RingHeader header{};
  std::string schema;
  // Whole records, oldest first, record_bytes each.
  std::vector<std::vector<unsigned char>> records;
  std::uint64_t torn = 0;  // slots skipped: being written when read or when the writer died
};
RingContents read_ring_file(const std::string& path);

}  // namespace ramp::rt
