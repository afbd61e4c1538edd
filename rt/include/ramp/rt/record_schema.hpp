// A fixed-size record struct described once by its visit(), for a recorder
// file to carry its own schema: the writer stores the text, any later build
// of the reader decodes the records from it, so a file outlives changes to
// the struct.
//
// The visit() protocol (a plain struct of arithmetic fields):
//   v.field(name, member, unit, meaning)
//   v.label(name, std::uint8_t member, label_of, meaning)   an enum stored as
//     its value; label_of(i) names value i ("?" past the last)
//
// Schema text: one line per field,
//   name \t type \t offset \t unit \t meaning \t labels ('|' separated)
// with type one of u8 u16 u32 u64 i8 i16 i32 i64 f32 f64.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

namespace ramp::rt {

template <class T>
constexpr const char* record_type_name() noexcept {
  if constexpr (std::is_same_v<T, bool> || std::is_same_v<T, std::uint8_t>) return "u8";
  if constexpr (std::is_same_v<T, std::uint16_t>) return "u16";
  if constexpr (std::is_same_v<T, std::uint32_t>) return "u32";
  if constexpr (std::is_same_v<T, std::uint64_t>) return "u64";
  if constexpr (std::is_same_v<T, std::int8_t>) return "i8";
  if constexpr (std::is_same_v<T, std::int16_t>) return "i16";
  if constexpr (std::is_same_v<T, std::int32_t>) return "i32";
  if constexpr (std::is_same_v<T, std::int64_t>) return "i64";
  if constexpr (std::is_same_v<T, float>) return "f32";
  if constexpr (std::is_same_v<T, double>) return "f64";
}

namespace detail {

template <class R>
class SchemaWriter {
 public:
  explicit SchemaWriter(const R& r) : base_(reinterpret_cast<const unsigned char*>(&r)) {}
  template <class T>
  void field(const char* name, const T& m, const char* unit, const char* meaning) {
    static_assert(std::is_arithmetic_v<T>, "record fields are plain numbers");
    line(name, record_type_name<T>(), offset(m), unit, meaning, "");
  }
  template <class F>
  void label(const char* name, const std::uint8_t& m, F label_of, const char* meaning) {
    std::string labels;
    for (int i = 0; i < 256; ++i) {
      const std::string l = label_of(i);
      if (l == "?") break;
      if (i > 0) labels += '|';
      labels += l;
    }
    line(name, "u8", offset(m), "", meaning, labels);
  }
  std::string text;

 private:
  template <class T>
  std::size_t offset(const T& m) const {
    return static_cast<std::size_t>(reinterpret_cast<const unsigned char*>(&m) - base_);
  }
  void line(const char* name, const char* type, std::size_t off, const char* unit,
            const char* meaning, const std::string& labels) {
    text += std::string(name) + '\t' + type + '\t' + std::to_string(off) + '\t' + unit + '\t' +
            meaning + '\t' + labels + '\n';
  }
  const unsigned char* base_;
};

}  // namespace detail

// The schema text of record struct R (R default-constructible, visit() const).
template <class R>
std::string record_schema() {
  static_assert(std::is_trivially_copyable_v<R>, "a record is copied as bytes");
  const R r{};
  detail::SchemaWriter<R> w(r);
  r.visit(w);
  return w.text;
}

// One field of a parsed schema.
struct RecordField {
  std::string name, type, unit, meaning;
  std::size_t offset = 0;
  std::vector<std::string> labels;  // an enum's names, empty otherwise
};

// Parses schema text; throws std::runtime_error on a malformed line or a
// field beyond record_bytes.
std::vector<RecordField> parse_record_schema(const std::string& text, std::size_t record_bytes);
// The field's value in `record` as a double (labels aside).
double record_value(const RecordField& f, const unsigned char* record) noexcept;
// The field's value as text: the label for an enum, %.9g for a float,
// the integer for the rest.
std::string record_text(const RecordField& f, const unsigned char* record);

}  // namespace ramp::rt
