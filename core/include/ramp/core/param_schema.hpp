// The parameter schema protocol shared by every settings struct in the project.
//
// A settings struct describes its own fields once, in a member template
//
//   template <class V> void visit(V& v) {
//     v.value("resolution_m", resolution_m, 0.02, 2.0, "m", "grid cell size");
//     v.choice("method", method, kMapMethodNames, "how free space is made");
//     v.text("interface", interface, "SocketCAN interface name");
//     v.section("ground", ground);  // a nested struct with its own visit()
//   }
//
// and the configuration loader (app/), the printer of `ramp check-config` and
// the tests walk that one description. Limits are inclusive; `value` works for
// any arithmetic type (bool too: its limits are ignored). Nothing here does I/O:
// the protocol is only templates, so core/ stays pure.
#pragma once

#include <array>
#include <string_view>
#include <utility>

namespace ramp::core {

// Name table for an enum choice: {{"inflation", Method::kInflation}, ...}.
template <class Enum, std::size_t N>
using ChoiceNames = std::array<std::pair<std::string_view, Enum>, N>;

template <class Enum, std::size_t N>
constexpr std::string_view choice_name(const ChoiceNames<Enum, N>& names, Enum e) {
  for (const auto& [name, value] : names) {
    if (value == e) return name;
  }
  return "?";
}

}  // namespace ramp::core
