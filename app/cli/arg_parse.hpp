// Command-line parsing shared by the subcommands, on CLI11. Each subcommand
// builds one CLI::App named "ramp <command>", adds its options with the
// helpers below (which check the value and say what the flag wants) and
// calls parse_command_line(). The help text is generated from those options.
#pragma once

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "ramp/core/param_schema.hpp"

namespace ramp::app {

// Exit status of a usage error (an unknown flag, a missing or bad value).
inline constexpr int kUsageExitCode = 2;

// Readies `app` for the helpers below: a repeated option keeps its last value
// (as the hand-written parsers did), errors read "ramp <command>: <flag>: ...".
// Call before adding options.
void setup_command(CLI::App& app);

// Parses the arguments of one subcommand (argv[0] is its name). nullopt: go
// on and run; otherwise the exit status: 0 after --help (printed to stdout),
// kUsageExitCode after a usage error (printed to stderr with the flag named).
std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv);

// The accepted values of a number; `exclusive_lo` makes lo itself refused.
struct NumberRange {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool exclusive_lo = false;
};
inline constexpr NumberRange kAnyNumber{};
inline constexpr NumberRange kNonNegative{.lo = 0.0};
inline constexpr NumberRange kPositive{.lo = 0.0, .exclusive_lo = true};

// --flag V: one finite number within `range`.
CLI::Option* add_number(CLI::App& app, const std::string& flag, std::function<void(double)> set,
                        NumberRange range, const std::string& help);
// --flag N: one whole number in lo..hi.
CLI::Option* add_integer(CLI::App& app, const std::string& flag, std::function<void(long long)> set,
                         long long lo, long long hi, const std::string& help);
// --flag A,B,..: exactly `names.size()` comma-separated finite numbers, named
// in the help and in errors (e.g. {"X", "Y", "YAW"}).
CLI::Option* add_number_list(CLI::App& app, const std::string& flag,
                             std::function<void(const std::vector<double>&)> set,
                             const std::vector<std::string>& names, const std::string& help);
// --flag NAME: one of `allowed`; `set` gets its index.
CLI::Option* add_choice(CLI::App& app, const std::string& flag,
                        const std::vector<std::string>& allowed,
                        std::function<void(std::size_t)> set, const std::string& help);

// "0.25", "300": a number as the help shows a default.
std::string format_number(double v);

// Shorthands storing into a variable; its value now is the default the help
// shows. With std::optional<T>, unset means "not given" (no default shown).
template <class Out>
CLI::Option* add_number(CLI::App& app, const std::string& flag, Out& out, NumberRange range,
                        const std::string& help) {
  CLI::Option* o = add_number(
      app, flag, [&out](double v) { out = v; }, range, help);
  if constexpr (std::is_arithmetic_v<Out>) o->default_str(format_number(out));
  return o;
}
template <class Out>
CLI::Option* add_integer(CLI::App& app, const std::string& flag, Out& out, long long lo,
                         long long hi, const std::string& help) {
  CLI::Option* o = add_integer(
      app, flag, [&out](long long v) { out = static_cast<Out>(v); }, lo, hi, help);
  o->default_str(format_number(static_cast<double>(out)));
  return o;
}
template <class Out>
CLI::Option* add_integer(CLI::App& app, const std::string& flag, std::optional<Out>& out,
                         long long lo, long long hi, const std::string& help) {
  return add_integer(
      app, flag, [&out](long long v) { out = static_cast<Out>(v); }, lo, hi, help);
}

// --flag A,B,..: into an array of as many numbers as names.
template <std::size_t N>
CLI::Option* add_number_list(CLI::App& app, const std::string& flag, std::array<double, N>& out,
                             const std::vector<std::string>& names, const std::string& help) {
  if (names.size() != N) throw std::logic_error(flag + ": " + std::to_string(N) + " names wanted");
  return add_number_list(
      app, flag,
      [&out](const std::vector<double>& v) { std::copy(v.begin(), v.end(), out.begin()); }, names,
      help);
}

// The names of a config choice table, in order (for add_choice).
template <class Enum, std::size_t N>
std::vector<std::string> choice_names(const core::ChoiceNames<Enum, N>& names) {
  std::vector<std::string> out;
  for (const auto& [name, value] : names) out.emplace_back(name);
  return out;
}
// --flag NAME with the names of a config choice table; stores the value.
template <class Enum, std::size_t N, class Out>
CLI::Option* add_choice(CLI::App& app, const std::string& flag, Out& out,
                        const core::ChoiceNames<Enum, N>& names, const std::string& help) {
  return add_choice(
      app, flag, choice_names(names), [&out, &names](std::size_t i) { out = names[i].second; },
      help);
}

}  // namespace ramp::app
