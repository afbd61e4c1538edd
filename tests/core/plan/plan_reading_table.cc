// Prints the table of docs/planner.md, "Readings of equation (1)": for each
// reading and alpha in {25, 60, 75}, the mean speed in known and in unknown
// space of one converged plan on each constructed map (plan_scenarios.hpp),
// and whether a goal inside unknown space is reached; P1 for comparison.
// Deterministic (fixed seed): the same table on every run.
//   plan_reading_table [--rest] [--samples K] [--iterations N] [reading ...]
// (default: every reading, cruising start, K = 1024, 40 iterations: the tests' settings)
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string_view>

#include "plan_scenarios.hpp"

namespace {

using namespace ramp::core;
using namespace ramp::core::test;

constexpr double kAlphas[3] = {25.0, 60.0, 75.0};

struct Options {
  bool cruising = true;
  int samples = 1024;
  int iterations = 40;
};

void print_header() {
  std::printf("| plan | alpha |");
  for (ScenarioId id : kAllScenarios) std::printf(" %s |", make_scenario(id).name);
  std::printf("\n|---|---|");
  for (std::size_t i = 0; i < kAllScenarios.size(); ++i) std::printf("---|");
  std::printf("\n");
}

// One cell: known / unknown mean speed; where the goal is on the map, + if reached.
void print_row(const char* plan, double alpha, const Scenario* scenarios, Pipeline pipeline,
               CostReading reading, const Options& o) {
  std::printf("| %s | %.0f |", plan, alpha);
  for (std::size_t i = 0; i < kAllScenarios.size(); ++i) {
    PlannerParams p = scenario_params(pipeline, reading, alpha);
    p.samples = o.samples;
    p.iterations = o.iterations;
    const SpeedStats s = plan_scenario(scenarios[i], p, o.cruising);
    const bool goal_on_map = kAllScenarios[i] == ScenarioId::kGoalInUnknown ||
                             kAllScenarios[i] == ScenarioId::kGoalInKnown;
    if (s.unknown > 0) {
      std::printf(" %.2f / %.2f", s.mean_known_mps, s.mean_unknown_mps);
    } else {
      std::printf(" %.2f / -", s.mean_known_mps);  // no state in unknown space
    }
    std::printf("%s |", goal_on_map ? (s.reaches_goal ? " reached" : " NOT reached") : "");
    std::fflush(stdout);
  }
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  Scenario scenarios[kAllScenarios.size()];
  for (std::size_t i = 0; i < kAllScenarios.size(); ++i) {
    scenarios[i] = make_scenario(kAllScenarios[i]);
  }
  Options o;
  bool named[64] = {};
  int names = 0;
  for (int a = 1; a < argc && a < 64; ++a) {
    const std::string_view arg = argv[a];
    if (arg == "--rest") {
      o.cruising = false;
    } else if (arg == "--samples" && a + 1 < argc) {
      o.samples = std::atoi(argv[++a]);
    } else if (arg == "--iterations" && a + 1 < argc) {
      o.iterations = std::atoi(argv[++a]);
    } else {
      named[a] = true;
      ++names;
    }
  }
  std::printf("mean speed in known / unknown space (m/s), K %d, %d iterations, start %s\n\n",
              o.samples, o.iterations, o.cruising ? "at 5 m/s" : "from rest");
  print_header();
  for (const auto& [name, reading] : kCostReadingNames) {
    bool wanted = names == 0;
    for (int a = 1; a < argc && a < 64; ++a)
      wanted |= named[a] && std::string_view(argv[a]) == name;
    if (!wanted) continue;
    char plan[64];
    std::snprintf(plan, sizeof plan, "P1 (%.*s phi)", static_cast<int>(name.size()), name.data());
    print_row(plan, 60.0, scenarios, Pipeline::kP1, reading, o);
    std::snprintf(plan, sizeof plan, "RAMP %.*s", static_cast<int>(name.size()), name.data());
    for (double alpha : kAlphas) {
      print_row(plan, alpha, scenarios, Pipeline::kRamp, reading, o);
    }
  }
  return 0;
}
