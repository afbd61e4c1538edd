// ramp-sim: the MuJoCo test bench. `ramp-sim --help` lists the commands,
// `ramp-sim COMMAND --help` a command's options (CLI11, as `ramp`). Exit
// status: 0 ok, 1 failure, 2 a usage or configuration error.
#include <cstdio>
#include <exception>
#include <string>
#include <string_view>

#include "app/cli/arg_parse.hpp"
#include "app/config/settings.hpp"
#include "app/sim/commands.hpp"
#include "app/sim/experiment.hpp"

namespace {

using ramp::sim::Options;

struct Command {
  const char* name;
  const char* summary;      // the line in `ramp-sim --help`
  const char* description;  // the head of `ramp-sim NAME --help`
  int (*run)(const Options&);
};

constexpr Command kCommands[] = {
    {"check-scenario", "every value of a scenario file, with unit and meaning",
     "Checks a scenario file and prints every value with its unit and meaning.",
     ramp::sim::check_scenario_command},
    {"run", "one trial, printed (and written with --out)",
     "One software-in-the-loop trial of a pipeline on a scenario, or on a family's sample for "
     "the seed, printed and written with --out.",
     ramp::sim::run_command},
    {"sample-family", "a family's scenario for a seed",
     "Prints (or writes with --out) the scenario a family samples for a seed.",
     ramp::sim::sample_family_command},
    {"experiment", "trials of every pipeline on the same seeds, with the summary",
     "Trials of every pipeline on the same seeds, side by side on the cores: manifest.json "
     "first, trials.csv a row as each trial ends, traces/, summary.md and the figures. "
     "--shard (or an array job's task) runs a part, --resume keeps the trials already run.",
     ramp::sim::run_experiment},
    {"merge", "the --shard parts of one experiment joined, with the summary",
     "Joins the parts of one experiment (the same manifest.json experiment, every trial "
     "once) into one trials.csv, with its summary and figures.",
     ramp::sim::merge_parts},
    {"hil", "one real-time trial of the ramp binary as its own process",
     "Hardware in the loop: one real-time trial of the ramp binary as its own process over "
     "UDP, CAN and DDS, then the SIL trial of the same scenario and seed and a comparison.",
     ramp::sim::run_hil_command},
};

void print_help(std::FILE* out) {
  std::fprintf(out,
               "ramp-sim: the MuJoCo test bench of ramp\n\n"
               "usage: ramp-sim COMMAND [OPTIONS]\n       ramp-sim --help\n\ncommands:\n");
  for (const auto& c : kCommands) std::fprintf(out, "  ramp-sim %-16s%s\n", c.name, c.summary);
  std::fprintf(out,
               "\nramp-sim COMMAND --help lists the options of a command. Exit status 2: a "
               "usage error.\n");
}

int run(const Command& c, int argc, char** argv) {
  Options o;
  CLI::App app(c.description, std::string("ramp-sim ") + c.name);
  ramp::app::setup_command(app);
  ramp::sim::add_command_options(app, c.name, o);
  if (const auto rc = ramp::app::parse_command_line(app, argc, argv)) return *rc;
  ramp::sim::finish_options(c.name, o);
  return c.run(o);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    print_help(stderr);
    return ramp::app::kUsageExitCode;
  }
  const std::string_view arg = argv[1];
  if (arg == "--help" || arg == "-h" || arg == "help") {
    print_help(stdout);
    return 0;
  }
  try {
    for (const auto& c : kCommands) {
      if (arg == c.name) return run(c, argc - 1, argv + 1);
    }
  } catch (const ramp::app::ConfigError& e) {
    std::fprintf(stderr, "ramp-sim: %s\n", e.what());
    return ramp::app::kUsageExitCode;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ramp-sim: %s\n", e.what());
    return 1;
  }
  std::fprintf(stderr, "ramp-sim: unknown command '%s'\n\n", argv[1]);
  print_help(stderr);
  return ramp::app::kUsageExitCode;
}
