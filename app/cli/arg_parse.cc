#include "app/cli/arg_parse.hpp"

#include <cmath>
#include <cstdlib>

namespace ramp::app {

bool parse_number_list(const char* text, double* out, int n) {
  const char* p = text;
  for (int i = 0; i < n; ++i) {
    char* end = nullptr;
    out[i] = std::strtod(p, &end);
    if (end == p || !std::isfinite(out[i])) return false;
    p = end;
    if (i + 1 < n) {
      if (*p != ',') return false;
      ++p;
    }
  }
  return *p == '\0';
}

}  // namespace ramp::app
