#include "app/sim/settings_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <string_view>
#include <type_traits>
#include <vector>

#include "ramp/core/param_schema.hpp"

namespace ramp::sim {
namespace {

// A visitor for the schema: one YAML map entry per key.
class YamlWriter {
 public:
  explicit YamlWriter(YAML::Emitter& out) : out_(out) {}

  template <class T, class L>
  void value(std::string_view key, T& field, L, L, std::string_view, std::string_view) {
    out_ << YAML::Key << std::string(key) << YAML::Value;
    if constexpr (std::is_same_v<T, bool>) {
      out_ << field;
    } else if constexpr (std::is_integral_v<T>) {
      out_ << static_cast<long long>(field);  // no uint8_t written as a character
    } else {
      out_ << static_cast<double>(field);
    }
  }
  template <class Enum, std::size_t N>
  void choice(std::string_view key, Enum& field, const core::ChoiceNames<Enum, N>& names,
              std::string_view) {
    out_ << YAML::Key << std::string(key) << YAML::Value
         << std::string(core::choice_name(names, field));
  }
  void text(std::string_view key, std::string& field, std::string_view) {
    out_ << YAML::Key << std::string(key) << YAML::Value << YAML::DoubleQuoted << field;
  }
  void text_list(std::string_view key, std::vector<std::string>& field, std::string_view) {
    out_ << YAML::Key << std::string(key) << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (const auto& s : field) out_ << YAML::DoubleQuoted << s;
    out_ << YAML::EndSeq;
  }
  template <class S>
  void section(std::string_view key, S& sub) {
    out_ << YAML::Key << std::string(key) << YAML::Value << YAML::BeginMap;
    sub.visit(*this);
    out_ << YAML::EndMap;
  }

 private:
  YAML::Emitter& out_;
};

}  // namespace

std::string settings_to_yaml(const app::Settings& settings) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  app::Settings copy = settings;  // visit() takes non-const references
  YamlWriter w(out);
  copy.visit(w);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace ramp::sim
