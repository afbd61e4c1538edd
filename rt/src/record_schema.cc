#include "ramp/rt/record_schema.hpp"

#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace ramp::rt {
namespace {

std::size_t type_bytes(const std::string& t) {
  if (t == "u8" || t == "i8") return 1;
  if (t == "u16" || t == "i16") return 2;
  if (t == "u32" || t == "i32" || t == "f32") return 4;
  if (t == "u64" || t == "i64" || t == "f64") return 8;
  return 0;
}

template <class T>
T load(const unsigned char* p) noexcept {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string part;
  std::istringstream in(s);
  while (std::getline(in, part, sep)) out.push_back(part);
  if (!s.empty() && s.back() == sep) out.emplace_back();
  return out;
}

}  // namespace

std::vector<RecordField> parse_record_schema(const std::string& text, std::size_t record_bytes) {
  std::vector<RecordField> fields;
  std::istringstream in(text);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const std::vector<std::string> cols = split(line, '\t');
    const auto bad = [n](const std::string& what) {
      return std::runtime_error("record schema line " + std::to_string(n) + ": " + what);
    };
    if (cols.size() != 6) throw bad("expected 6 tab-separated columns");
    RecordField f{.name = cols[0], .type = cols[1], .unit = cols[3], .meaning = cols[4]};
    const std::size_t size = type_bytes(f.type);
    if (size == 0) throw bad("unknown type '" + f.type + "'");
    try {
      f.offset = std::stoul(cols[2]);
    } catch (const std::exception&) {
      throw bad("offset '" + cols[2] + "' is not a number");
    }
    if (f.offset + size > record_bytes) throw bad("field '" + f.name + "' beyond the record");
    if (!cols[5].empty()) f.labels = split(cols[5], '|');
    fields.push_back(std::move(f));
  }
  return fields;
}

double record_value(const RecordField& f, const unsigned char* record) noexcept {
  const unsigned char* p = record + f.offset;
  const std::string& t = f.type;
  if (t == "u8") return load<std::uint8_t>(p);
  if (t == "u16") return load<std::uint16_t>(p);
  if (t == "u32") return load<std::uint32_t>(p);
  if (t == "u64") return static_cast<double>(load<std::uint64_t>(p));
  if (t == "i8") return load<std::int8_t>(p);
  if (t == "i16") return load<std::int16_t>(p);
  if (t == "i32") return load<std::int32_t>(p);
  if (t == "i64") return static_cast<double>(load<std::int64_t>(p));
  if (t == "f32") return load<float>(p);
  return load<double>(p);
}

std::string record_text(const RecordField& f, const unsigned char* record) {
  const unsigned char* p = record + f.offset;
  char buf[64];
  if (!f.labels.empty()) {
    const std::uint8_t v = load<std::uint8_t>(p);
    return v < f.labels.size() ? f.labels[v] : std::to_string(v);
  }
  if (f.type == "f32" || f.type == "f64") {
    std::snprintf(buf, sizeof buf, "%.9g", record_value(f, record));
    return buf;
  }
  if (f.type == "u64") return std::to_string(load<std::uint64_t>(p));
  if (f.type == "i64") return std::to_string(load<std::int64_t>(p));
  return std::to_string(static_cast<long long>(record_value(f, record)));
}

}  // namespace ramp::rt
