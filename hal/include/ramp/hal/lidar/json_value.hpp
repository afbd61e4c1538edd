// A small JSON reader for the Ouster metadata (hal links no JSON library).
// Configuration time only: parse() throws std::runtime_error with the offset.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace ramp::hal {

struct JsonValue {
  enum class Type { kNull, kBool, kNumber, kString, kArray, kObject };
  Type type = Type::kNull;
  bool boolean = false;
  double number = 0.0;
  std::string string;
  std::vector<JsonValue> array;
  std::map<std::string, JsonValue> object;

  static JsonValue parse(const std::string& text);
  // Lookups that throw a clear error when the key or type is wrong.
  const JsonValue& at(const std::string& key) const;
  const JsonValue* find(const std::string& key) const;
  double as_number() const;
  const std::string& as_string() const;
  std::vector<double> as_numbers() const;
};

}  // namespace ramp::hal
