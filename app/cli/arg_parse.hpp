// Small command-line helpers shared by the subcommands.
#pragma once

namespace ramp::app {

// Parses exactly n comma-separated finite numbers ("1.5,-2,0.3"); false on
// anything else, leaving `out` partly written.
bool parse_number_list(const char* text, double* out, int n);

}  // namespace ramp::app
