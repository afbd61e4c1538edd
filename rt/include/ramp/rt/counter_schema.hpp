// Walking counter structs through their visit() description, so a status
// line, a final report and a telemetry message are produced from the one
// description each struct gives of itself (nothing keeps a hand-written list).
//
// The visit() protocol (see counter.hpp):
//   v.counter(name, const Counter&, unit, meaning)   one counter
//   v.section(name, const Sub&)                      a nested counter struct
//
//   rt::for_each_counter(wheels.counters(), [](const rt::CounterInfo& c) { ... }, "can");
//   char line[512];
//   rt::format_counters(wheels.counters(), line, sizeof line, {.prefix = "can", .separator = ' '});
//
// Both are allocation-free and lock-free (any thread); format_counters uses
// snprintf, so keep it off the control path. counters_to_string allocates.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>

#include "ramp/rt/counter.hpp"

namespace ramp::rt {

struct CounterInfo {
  const char* name;     // dotted path: prefix.section.name (valid during the call only)
  std::uint64_t value;  // the counter's value when it was read
  const char* unit;
  const char* meaning;
};

namespace detail {

template <class F>
class CounterWalker {
 public:
  CounterWalker(F& f, const char* prefix) noexcept : f_(f) { len_ = append(0, prefix); }
  void counter(const char* name, const Counter& c, const char* unit, const char* meaning) {
    const std::size_t saved = len_;
    append(len_, name);
    f_(CounterInfo{path_, c.load(), unit, meaning});
    truncate(saved);
  }
  template <class S>
  void section(const char* name, const S& s) {
    const std::size_t saved = len_;
    len_ = append(len_, name);
    s.visit(*this);
    truncate(saved);
  }

 private:
  // Appends "." (unless at the start) and `part`; truncates silently at the
  // buffer size (names are short literals; a long one is cut, never overrun).
  std::size_t append(std::size_t at, const char* part) noexcept {
    if (part == nullptr || *part == '\0') return at;
    if (at > 0 && at + 1 < sizeof path_) path_[at++] = '.';
    while (*part != '\0' && at + 1 < sizeof path_) path_[at++] = *part++;
    path_[at] = '\0';
    return at;
  }
  void truncate(std::size_t at) noexcept {
    len_ = at;
    path_[at] = '\0';
  }

  F& f_;
  char path_[128] = {};
  std::size_t len_ = 0;
};

}  // namespace detail

// Calls f(const CounterInfo&) for every counter that s.visit() describes.
template <class S, class F>
void for_each_counter(const S& s, F&& f, const char* prefix = "") {
  detail::CounterWalker<F> w(f, prefix);
  s.visit(w);
}

struct CounterFormat {
  const char* prefix = "";  // e.g. the component: "can", "lidar"
  char separator = '\n';    // '\n': one per line (report); ' ': a status line
  bool skip_zero = false;   // status lines: only what happened
  bool with_unit = false;   // "name=value unit"
};

// Writes "name=value" entries into buf (always NUL-terminated when cap > 0).
// Returns the length it needed: a result >= cap means the text was cut.
template <class S>
std::size_t format_counters(const S& s, char* buf, std::size_t cap, const CounterFormat& fmt = {}) {
  std::size_t used = 0;
  bool cut = false;  // once an entry did not fit, later (shorter) ones are not written either
  if (cap > 0) buf[0] = '\0';
  auto put = [&](const CounterInfo& c) {
    if (fmt.skip_zero && c.value == 0) return;
    char entry[192];
    const int n = fmt.with_unit && c.unit != nullptr && *c.unit != '\0'
                      ? std::snprintf(entry, sizeof entry, "%s=%llu %s", c.name,
                                      static_cast<unsigned long long>(c.value), c.unit)
                      : std::snprintf(entry, sizeof entry, "%s=%llu", c.name,
                                      static_cast<unsigned long long>(c.value));
    if (n < 0) return;
    const std::size_t len = std::strlen(entry);
    const std::size_t need = len + (used > 0 ? 1 : 0);
    if (!cut && used + need < cap) {
      if (used > 0) buf[used] = fmt.separator;
      std::memcpy(buf + used + (used > 0 ? 1 : 0), entry, len + 1);
    } else {
      cut = true;
    }
    used += need;
  };
  for_each_counter(s, put, fmt.prefix);
  return used;
}

// Configuration-time / report convenience (allocates).
template <class S>
std::string counters_to_string(const S& s, const CounterFormat& fmt = {}) {
  std::string out;
  for_each_counter(
      s,
      [&](const CounterInfo& c) {
        if (fmt.skip_zero && c.value == 0) return;
        if (!out.empty()) out += fmt.separator;
        out += c.name;
        out += '=';
        out += std::to_string(c.value);
        if (fmt.with_unit && c.unit != nullptr && *c.unit != '\0') {
          out += ' ';
          out += c.unit;
        }
      },
      fmt.prefix);
  return out;
}

// a += b, counter by counter (one struct type: one visit() order), e.g. the
// counters of passes already finished plus the current pass's. Real-time
// safe; `a`'s writer thread only. Structs of up to kMaxSummed counters.
inline constexpr std::size_t kMaxSummed = 64;
namespace detail {
struct CounterList {
  const Counter* c[kMaxSummed] = {};
  std::size_t n = 0;
  void counter(const char*, const Counter& x, const char*, const char*) noexcept {
    if (n < kMaxSummed) c[n++] = &x;
  }
  template <class S>
  void section(const char*, const S& s) {
    s.visit(*this);
  }
};
}  // namespace detail
template <class S>
void add_counters(S& a, const S& b) noexcept {
  detail::CounterList to, from;
  a.visit(to);
  b.visit(from);
  // `a` is not const: its counters may be written through the description.
  for (std::size_t i = 0; i < to.n && i < from.n; ++i) {
    const_cast<Counter*>(to.c[i])->add(from.c[i]->load());
  }
}

}  // namespace ramp::rt
