// A minimal reader of MCAP records for the writer's tests: walks a byte
// buffer record by record (opcode, uint64 length, content). The independent
// reader is @mcap/core in tests/interop; this one lets a unit test look at
// offsets and fields.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace ramp::test {

struct RecordView {
  std::uint8_t op = 0;
  std::size_t at = 0;  // offset of the opcode
  std::uint64_t length = 0;
  const std::uint8_t* content = nullptr;
};

inline std::uint64_t le(const std::uint8_t* p, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= std::uint64_t{p[i]} << (8 * i);
  return v;
}

inline RecordView record_at(const std::vector<std::uint8_t>& b, std::size_t at) {
  return {b[at], at, le(&b[at + 1], 8), &b[at + 9]};
}

// Every record from `from` up to `to` (exclusive).
inline std::vector<RecordView> records(const std::vector<std::uint8_t>& b, std::size_t from,
                                       std::size_t to) {
  std::vector<RecordView> out;
  while (from + 9 <= to) {
    out.push_back(record_at(b, from));
    from += 9 + out.back().length;
  }
  return out;
}

inline std::string str_at(const std::uint8_t* p) {
  return std::string(reinterpret_cast<const char*>(p + 4), le(p, 4));
}

// The footer of a complete file (before the trailing magic).
inline RecordView footer(const std::vector<std::uint8_t>& b) {
  return record_at(b, b.size() - 8 - 9 - 20);
}

// The summary's Statistics record (opcode 0x0B); length 0 when absent.
inline RecordView statistics(const std::vector<std::uint8_t>& b) {
  const RecordView f = footer(b);
  for (const RecordView& r : records(b, le(f.content, 8), le(f.content + 8, 8))) {
    if (r.op == 0x0B) return r;
  }
  return {};
}

// A file that begins and ends with the magic, read whole.
inline bool has_both_magics(const std::vector<std::uint8_t>& b) {
  static constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
  return b.size() > 16 && std::memcmp(b.data(), kMagic, 8) == 0 &&
         std::memcmp(b.data() + b.size() - 8, kMagic, 8) == 0;
}

}  // namespace ramp::test
