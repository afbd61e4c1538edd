#include "ramp/hal/lidar/json_value.hpp"

#include <cstdlib>
#include <stdexcept>

namespace ramp::hal {
namespace {

class Parser {
 public:
  explicit Parser(const std::string& t) : t_(t) {}
  JsonValue document() {
    JsonValue v = value(0);
    ws();
    if (i_ != t_.size()) fail("trailing characters");
    return v;
  }

 private:
  [[noreturn]] void fail(const char* what) const {
    throw std::runtime_error(std::string("json: ") + what + " at offset " + std::to_string(i_));
  }
  void ws() {
    while (i_ < t_.size() && (t_[i_] == ' ' || t_[i_] == '\n' || t_[i_] == '\r' || t_[i_] == '\t'))
      ++i_;
  }
  bool eat(char c) {
    ws();
    if (i_ < t_.size() && t_[i_] == c) {
      ++i_;
      return true;
    }
    return false;
  }
  void expect(char c) {
    if (!eat(c)) fail("unexpected character");
  }
  bool word(const char* w) {
    std::size_t n = 0;
    while (w[n] != '\0') ++n;
    if (t_.compare(i_, n, w) == 0) {
      i_ += n;
      return true;
    }
    return false;
  }
  std::string str() {
    expect('"');
    std::string out;
    while (i_ < t_.size() && t_[i_] != '"') {
      char c = t_[i_++];
      if (c == '\\') {
        if (i_ >= t_.size()) fail("bad escape");
        const char e = t_[i_++];
        switch (e) {
          case 'n':
            out += '\n';
            break;
          case 't':
            out += '\t';
            break;
          case 'r':
            out += '\r';
            break;
          case 'b':
            out += '\b';
            break;
          case 'f':
            out += '\f';
            break;
          case 'u':
            if (i_ + 4 > t_.size()) fail("bad \\u escape");
            i_ += 4;  // metadata is ASCII; keep a placeholder
            out += '?';
            break;
          default:
            out += e;
            break;
        }
      } else {
        out += c;
      }
    }
    if (i_ >= t_.size()) fail("unterminated string");
    ++i_;
    return out;
  }
  JsonValue value(int depth) {
    if (depth > 64) fail("nesting too deep");
    ws();
    if (i_ >= t_.size()) fail("unexpected end");
    JsonValue v;
    const char c = t_[i_];
    if (c == '{') {
      ++i_;
      v.type = JsonValue::Type::kObject;
      if (eat('}')) return v;
      do {
        ws();
        std::string k = str();
        expect(':');
        v.object[k] = value(depth + 1);
      } while (eat(','));
      expect('}');
    } else if (c == '[') {
      ++i_;
      v.type = JsonValue::Type::kArray;
      if (eat(']')) return v;
      do {
        v.array.push_back(value(depth + 1));
      } while (eat(','));
      expect(']');
    } else if (c == '"') {
      v.type = JsonValue::Type::kString;
      v.string = str();
    } else if (word("true")) {
      v.type = JsonValue::Type::kBool;
      v.boolean = true;
    } else if (word("false")) {
      v.type = JsonValue::Type::kBool;
    } else if (word("null")) {
    } else {
      const char* begin = t_.c_str() + i_;
      char* end = nullptr;
      v.number = std::strtod(begin, &end);
      if (end == begin) fail("bad value");
      v.type = JsonValue::Type::kNumber;
      i_ += static_cast<std::size_t>(end - begin);
    }
    return v;
  }
  const std::string& t_;
  std::size_t i_ = 0;
};

}  // namespace

JsonValue JsonValue::parse(const std::string& text) { return Parser(text).document(); }

const JsonValue* JsonValue::find(const std::string& key) const {
  if (type != Type::kObject) return nullptr;
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &it->second;
}

const JsonValue& JsonValue::at(const std::string& key) const {
  const JsonValue* v = find(key);
  if (v == nullptr) throw std::runtime_error("json: missing key '" + key + "'");
  return *v;
}

double JsonValue::as_number() const {
  if (type != Type::kNumber) throw std::runtime_error("json: expected a number");
  return number;
}

const std::string& JsonValue::as_string() const {
  if (type != Type::kString) throw std::runtime_error("json: expected a string");
  return string;
}

std::vector<double> JsonValue::as_numbers() const {
  if (type != Type::kArray) throw std::runtime_error("json: expected an array");
  std::vector<double> out;
  for (const auto& e : array) out.push_back(e.as_number());
  return out;
}

}  // namespace ramp::hal
