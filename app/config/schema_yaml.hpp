// Walkers of the parameter schema (the visit() of every params struct) over
// YAML: read a file into a struct, list its keys, describe its values. One
// description per struct, read the same way for robot configs and bench
// scenarios. Configuration time only: everything here allocates and may throw.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstddef>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "ramp/core/param_schema.hpp"

namespace ramp::app::schema {

std::string join(const std::string& path, std::string_view key);
// " (line L, column C)" of a node, 1-based; empty when yaml-cpp has no mark.
std::string where_in_file(const YAML::Node& n);
std::string where_in_file(const YAML::Mark& m);
// What a node holds, for "found '...'" in a problem.
std::string scalar_text(const YAML::Node& n);

template <class T>
std::string show(T v) {
  std::ostringstream s;
  if constexpr (std::is_same_v<T, bool>) {
    s << (v ? "true" : "false");
  } else {
    s << v;
  }
  return s.str();
}

// Parses one YAML document; a second document ("---") is a problem, never
// silently ignored. Every yaml-cpp failure (syntax, bad escapes,
// recursion depth, non-UTF-8 bytes, ...) and a text above kMaxTextBytes
// becomes a problem with its place; the node is then Undefined.
inline constexpr std::size_t kMaxTextBytes = 1u << 20;
YAML::Node parse_document(const std::string& text, std::vector<std::string>& problems);

// Whether a dotted key path ("map.ground.cell_size_m") is set in a parsed
// document: present and not null (a null value keeps the default).
bool has_key(const YAML::Node& root, const std::string& path);

// Keeps the report readable when a file is garbage: the first kMaxProblems
// problems, then one line saying how many more there were.
inline constexpr std::size_t kMaxProblems = 50;
void cap_problems(std::vector<std::string>& problems);

// Walks the schema against one YAML mapping, collecting every problem.
class YamlReader {
 public:
  YamlReader(YAML::Node node, std::string path, std::vector<std::string>& problems)
      : node_(std::move(node)), path_(std::move(path)), problems_(problems) {}

  template <class T, class L>
  void value(std::string_view key, T& field, L min_limit, L max_limit, std::string_view unit,
             std::string_view /*doc*/) {
    const T min = static_cast<T>(min_limit);
    const T max = static_cast<T>(max_limit);
    const YAML::Node n = child(key);
    if (!n) return;
    if constexpr (std::is_same_v<T, bool>) {
      bool b = false;
      if (!n.IsScalar() || !YAML::convert<bool>::decode(n, b)) {
        problem(key, n, "true or false");
        return;
      }
      field = b;
    } else {
      const std::string units = unit.empty() ? "" : " " + std::string(unit);
      const std::string allowed = std::string(std::is_integral_v<T> ? "an integer" : "a number") +
                                  " in [" + show(min) + ", " + show(max) + "]" + units;
      T parsed{};
      if (!n.IsScalar() || !YAML::convert<T>::decode(n, parsed)) {
        problem(key, n, allowed);
        return;
      }
      if constexpr (std::is_floating_point_v<T>) {
        if (!std::isfinite(parsed)) {
          problem(key, n, allowed);
          return;
        }
      }
      if (parsed < min || parsed > max) {
        problem(key, n, allowed);
        return;
      }
      field = parsed;
    }
  }

  template <class Enum, std::size_t N>
  void choice(std::string_view key, Enum& field, const core::ChoiceNames<Enum, N>& names,
              std::string_view /*doc*/) {
    const YAML::Node n = child(key);
    if (!n) return;
    std::string allowed = "one of";
    for (const auto& [name, value] : names) {
      if (n.IsScalar() && n.Scalar() == name) {
        field = value;
        return;
      }
      allowed += " '" + std::string(name) + "'";
    }
    problem(key, n, allowed);
  }

  void text(std::string_view key, std::string& field, std::string_view /*doc*/) {
    const YAML::Node n = child(key);
    if (!n) return;
    if (!n.IsScalar()) {
      problem(key, n, "a string");
      return;
    }
    field = n.Scalar();
  }

  void text_list(std::string_view key, std::vector<std::string>& field, std::string_view doc);

  template <class S>
  void section(std::string_view key, S& sub) {
    const YAML::Node n = child(key);
    if (!n) return;
    if (!n.IsMap()) {
      problem(key, n, "a mapping of keys");
      return;
    }
    YamlReader inner(n, join(path_, key), problems_);
    sub.visit(inner);
    inner.report_unknown_keys();
  }

  // Keys the schema did not ask for, keys that are not plain scalars (a
  // complex "? [a, b]" key) and keys given twice.
  void report_unknown_keys();

 private:
  YAML::Node child(std::string_view key);
  void problem(std::string_view key, const YAML::Node& n, const std::string& allowed);

  YAML::Node node_;
  std::string path_;
  std::vector<std::string>& problems_;
  std::set<std::string> seen_;
};

// Prints "path.key: value  # [unit] doc" for every setting.
class Describer {
 public:
  explicit Describer(std::ostringstream& out, std::string path = "")
      : out_(out), path_(std::move(path)) {}

  template <class T, class L>
  void value(std::string_view key, T& field, L, L, std::string_view unit, std::string_view doc) {
    line(key, show(field), unit, doc);
  }
  template <class Enum, std::size_t N>
  void choice(std::string_view key, Enum& field, const core::ChoiceNames<Enum, N>& names,
              std::string_view doc) {
    line(key, std::string(core::choice_name(names, field)), "", doc);
  }
  void text(std::string_view key, std::string& field, std::string_view doc) {
    line(key, "\"" + field + "\"", "", doc);
  }
  void text_list(std::string_view key, std::vector<std::string>& field, std::string_view doc);
  template <class S>
  void section(std::string_view key, S& sub) {
    Describer inner(out_, join(path_, key));
    sub.visit(inner);
  }

 private:
  void line(std::string_view key, const std::string& value, std::string_view unit,
            std::string_view doc);
  std::ostringstream& out_;
  std::string path_;
};

// Lists every key path.
class KeyLister {
 public:
  KeyLister(std::vector<std::string>& keys, std::string path = "")
      : keys_(keys), path_(std::move(path)) {}
  template <class T, class L>
  void value(std::string_view key, T&, L, L, std::string_view, std::string_view) {
    keys_.push_back(join(path_, key));
  }
  template <class Enum, std::size_t N>
  void choice(std::string_view key, Enum&, const core::ChoiceNames<Enum, N>&, std::string_view) {
    keys_.push_back(join(path_, key));
  }
  void text(std::string_view key, std::string&, std::string_view) {
    keys_.push_back(join(path_, key));
  }
  void text_list(std::string_view key, std::vector<std::string>&, std::string_view) {
    keys_.push_back(join(path_, key));
  }
  template <class S>
  void section(std::string_view key, S& sub) {
    KeyLister inner(keys_, join(path_, key));
    sub.visit(inner);
  }

 private:
  std::vector<std::string>& keys_;
  std::string path_;
};

// One key of the schema as a reference lists it: the effective value of the
// struct walked, the type and limits the loader enforces, unit and meaning.
struct ParamRow {
  std::string section;  // the top-level section ("" for a top-level key)
  std::string key;      // the full key path
  std::string type;     // "number", "integer", "bool", "choice", "string", "list of strings"
  std::string value;
  std::string allowed;  // "[min, max]", "`a`, `b`", ...
  std::string unit;
  std::string doc;
};

// Collects a ParamRow for every key, in schema order.
class RowCollector {
 public:
  explicit RowCollector(std::vector<ParamRow>& rows, std::string path = "",
                        std::string section = "")
      : rows_(rows), path_(std::move(path)), section_(std::move(section)) {}

  template <class T, class L>
  void value(std::string_view key, T& field, L min_limit, L max_limit, std::string_view unit,
             std::string_view doc) {
    if constexpr (std::is_same_v<T, bool>) {
      row(key, "bool", show(field), "`true`, `false`", unit, doc);
    } else {
      row(key, std::is_integral_v<T> ? "integer" : "number", show(field),
          "[" + show(static_cast<T>(min_limit)) + ", " + show(static_cast<T>(max_limit)) + "]",
          unit, doc);
    }
  }
  template <class Enum, std::size_t N>
  void choice(std::string_view key, Enum& field, const core::ChoiceNames<Enum, N>& names,
              std::string_view doc) {
    std::string allowed;
    for (const auto& [name, value] : names) {
      allowed += (allowed.empty() ? "`" : ", `") + std::string(name) + "`";
    }
    row(key, "choice", std::string(core::choice_name(names, field)), allowed, "", doc);
  }
  void text(std::string_view key, std::string& field, std::string_view doc) {
    row(key, "string", "\"" + field + "\"", "any text", "", doc);
  }
  void text_list(std::string_view key, std::vector<std::string>& field, std::string_view doc);
  template <class S>
  void section(std::string_view key, S& sub) {
    RowCollector inner(rows_, join(path_, key), section_.empty() ? std::string(key) : section_);
    sub.visit(inner);
  }

 private:
  void row(std::string_view key, std::string type, std::string value, std::string allowed,
           std::string_view unit, std::string_view doc);
  std::vector<ParamRow>& rows_;
  std::string path_;
  std::string section_;
};

template <class T>
std::vector<ParamRow> rows_of(const T& target) {
  std::vector<ParamRow> rows;
  RowCollector collector(rows);
  T copy = target;  // visit() takes non-const references
  copy.visit(collector);
  return rows;
}

// The rows as Markdown: one "## section" heading and table per top-level
// section (top-level keys first, under "## top level"), columns key, type,
// default (the row's value), allowed, unit, meaning.
std::string markdown_tables(const std::vector<ParamRow>& rows);

// Reads a parsed document into `target` through its visit(): an empty
// document keeps the defaults; anything but a top-level mapping is a problem.
template <class T>
void read_document(const YAML::Node& root, T& target, std::vector<std::string>& problems) {
  if (!root.IsDefined() || root.IsNull()) return;
  if (!root.IsMap()) {
    problems.push_back("the top level must be a mapping of sections, found " + scalar_text(root) +
                       where_in_file(root));
    return;
  }
  YamlReader reader(root, "", problems);
  target.visit(reader);
  reader.report_unknown_keys();
}

template <class T>
std::vector<std::string> keys_of() {
  std::vector<std::string> keys;
  KeyLister lister(keys);
  T t;
  t.visit(lister);
  return keys;
}

template <class T>
std::string describe(const T& target) {
  std::ostringstream out;
  Describer d(out);
  T copy = target;  // visit() takes non-const references
  copy.visit(d);
  return out.str();
}

}  // namespace ramp::app::schema
