// ramp: the onboard navigation binary. Dispatches to the subcommands.
#include <cstdio>
#include <cstring>
#include <string_view>

#include "app/cli/commands.hpp"

namespace {

struct Command {
  const char* name;
  const char* usage;
  int (*run)(int, char**);
};

constexpr Command kCommands[] = {
    {"run", "run --config FILE [--rt off|best-effort|strict] [...]  start the robot stack",
     ramp::app::cmd_run},
    {"check-config", "check-config FILE        validate a config and print the effective settings",
     ramp::app::cmd_check_config},
    {"decode", "decode --pcap FILE --sensor vlp16|vlp32c|hdl32e|ouster [--calib F|--metadata F] --out DIR  capture to PCD scans",
     ramp::app::cmd_decode},
    {"plan", "plan --map DIR --start X,Y,YAW --goal X,Y --out PLAN.csv [--pipeline P] ...  plan on a saved map",
     ramp::app::cmd_plan},
    {"replay", "replay --config FILE --pcap FILE [...]  the whole stack on a LiDAR recording",
     ramp::app::cmd_replay},
    {"map", "map --cloud FILE [--labels FILE] [--pose x,y,z,r,p,y] [--method M] --out DIR  map one scan",
     ramp::app::cmd_map},
    {"top", "top [--config FILE] [--once]  live terminal view of a running ramp over DDS (q quits)",
     ramp::app::cmd_top},
    // commands: add above this line
};

void print_help(std::FILE* out) {
  std::fprintf(out,
               "ramp %s: risk-aware mapping and planning for fast off-road robots\n\n"
               "usage: ramp COMMAND [ARGS]\n\ncommands:\n",
               RAMP_VERSION);
  for (const auto& c : kCommands) std::fprintf(out, "  ramp %s\n", c.usage);
  std::fprintf(out, "\n  ramp --help | --version\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    print_help(stderr);
    return 2;
  }
  const std::string_view arg = argv[1];
  if (arg == "--help" || arg == "-h" || arg == "help") {
    print_help(stdout);
    return 0;
  }
  if (arg == "--version") {
    std::printf("ramp %s\n", RAMP_VERSION);
    return 0;
  }
  for (const auto& c : kCommands) {
    if (arg == c.name) return c.run(argc - 1, argv + 1);
  }
  std::fprintf(stderr, "ramp: unknown command '%s'\n\n", argv[1]);
  print_help(stderr);
  return 2;
}
