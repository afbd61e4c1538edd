// The ramp-sim command line. Configuration errors throw app::ConfigError.
#pragma once

#include <string>
#include <vector>

namespace ramp::sim {

inline constexpr const char* kUsage =
    "ramp-sim check-scenario FILE\n"
    "ramp-sim run --scenario FILE|--family FILE [--config F] [--pipeline p1|p2|p3|ramp|rampNN]\n"
    "             [--seed N] [--alpha-scale S] [--out DIR] [--write-scenario FILE]\n"
    "ramp-sim sample-family FILE [--seed N] [--out FILE]   # a family's scenario for seed N\n"
    "ramp-sim experiment --scenario FILE|--family FILE [--config F]\n"
    "             --pipelines p1,p2,p3,ramp25,ramp60,ramp75 --trials N --seed S --out DIR\n"
    "             [--jobs J] [--shard I/N] [--alpha-scale S] [--no-figures]\n"
    "             (--family: trial i samples its scenario from seed S + i; all pipelines run it)\n"
    "ramp-sim merge --out DIR PART_DIR...   # summary and figures from --shard parts\n"
    "ramp-sim hil --scenario FILE [--config F] [--pipeline P] [--seed N] [--out DIR]\n"
    "             [--ramp BINARY] [--no-sil] [--frames]   # real time, ramp run as its own "
    "process\n";

// Returns the exit status.
int dispatch(const std::vector<std::string>& args);
// ramp-sim hil (cmd_hil.cc).
int run_hil_command(const std::vector<std::string>& args);

}  // namespace ramp::sim
