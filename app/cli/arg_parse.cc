#include "app/cli/arg_parse.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <utility>

namespace ramp::app {
namespace {

// A finite number spelling the whole of `text`.
std::optional<double> to_number(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::string describe(const NumberRange& r) {
  const bool has_lo = std::isfinite(r.lo), has_hi = std::isfinite(r.hi);
  if (has_lo && has_hi)
    return "a number in [" + format_number(r.lo) + ", " + format_number(r.hi) + "]";
  if (has_lo)
    return std::string("a number ") + (r.exclusive_lo ? "> " : ">= ") + format_number(r.lo);
  if (has_hi) return "a number <= " + format_number(r.hi);
  return "a number";
}

bool in_range(double v, const NumberRange& r) {
  return (r.exclusive_lo ? v > r.lo : v >= r.lo) && v <= r.hi;
}

std::string join(const std::vector<std::string>& parts, const char* sep) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i == 0 ? "" : sep) + parts[i];
  return out;
}

// Thrown from an option's callback: CLI11 reports it as a usage error, as
// "<flag>: wants <what>, found '<value>'".
[[noreturn]] void refuse(const std::string& flag, const std::string& wants,
                         const std::string& found) {
  throw CLI::ValidationError(flag, "wants " + wants + ", found '" + found + "'");
}

}  // namespace

std::string format_number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void setup_command(CLI::App& app) {
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  app.failure_message([](const CLI::App* a, const CLI::Error& e) {
    return a->get_name() + ": " + e.what() + "\n(" + a->get_name() + " --help lists the options)\n";
  });
}

std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
    return std::nullopt;
  } catch (const CLI::Success& e) {  // --help
    return app.exit(e, std::cout, std::cerr);
  } catch (const CLI::ParseError& e) {
    (void)app.exit(e, std::cout, std::cerr);  // CLI11's own codes are 100+: ours is 2
    return kUsageExitCode;
  }
}

CLI::Option* add_number(CLI::App& app, const std::string& flag, std::function<void(double)> set,
                        NumberRange range, const std::string& help) {
  return app
      .add_option_function<std::string>(
          flag,
          [flag, range, set = std::move(set)](const std::string& text) {
            const auto v = to_number(text);
            if (!v || !in_range(*v, range)) refuse(flag, describe(range), text);
            set(*v);
          },
          help)
      ->type_name("V");
}

CLI::Option* add_integer(CLI::App& app, const std::string& flag, std::function<void(long long)> set,
                         long long lo, long long hi, const std::string& help) {
  return app
      .add_option_function<std::string>(
          flag,
          [flag, lo, hi, set = std::move(set)](const std::string& text) {
            char* end = nullptr;
            errno = 0;
            const long long v = std::strtoll(text.c_str(), &end, 10);
            if (end == text.c_str() || *end != '\0' || errno == ERANGE || v < lo || v > hi) {
              refuse(flag, "a whole number in " + std::to_string(lo) + ".." + std::to_string(hi),
                     text);
            }
            set(v);
          },
          help)
      ->type_name("N");
}

CLI::Option* add_number_list(CLI::App& app, const std::string& flag,
                             std::function<void(const std::vector<double>&)> set,
                             const std::vector<std::string>& names, const std::string& help) {
  const std::string spelled = join(names, ",");
  const std::string wants =
      spelled + " (" + std::to_string(names.size()) + " comma-separated numbers)";
  return app
      .add_option_function<std::string>(
          flag,
          [flag, wants, n = names.size(), set = std::move(set)](const std::string& text) {
            std::vector<double> values;
            for (std::size_t begin = 0;;) {
              const std::size_t comma = text.find(',', begin);
              const auto v = to_number(text.substr(begin, comma - begin));  // npos: to the end
              if (!v) refuse(flag, wants, text);
              values.push_back(*v);
              if (comma == std::string::npos) break;
              begin = comma + 1;
            }
            if (values.size() != n) refuse(flag, wants, text);
            set(values);
          },
          help)
      ->type_name(spelled);
}

CLI::Option* add_choice(CLI::App& app, const std::string& flag,
                        const std::vector<std::string>& allowed,
                        std::function<void(std::size_t)> set, const std::string& help) {
  return app
      .add_option_function<std::string>(
          flag,
          [flag, allowed, set = std::move(set)](const std::string& text) {
            for (std::size_t i = 0; i < allowed.size(); ++i) {
              if (text == allowed[i]) return set(i);
            }
            refuse(flag, "one of " + join(allowed, ", "), text);
          },
          help)
      ->type_name(join(allowed, "|"));
}

}  // namespace ramp::app
