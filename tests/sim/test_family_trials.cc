// A sample of the offroad family (config/scenarios/families/offroad.yaml),
// whole SIL trials with ramp60 on fixed seeds chosen to cover the family's
// kinds: oblique approaches to a hill, a side-slope traverse, a ditch, a
// saddle, rough ground and the real RELLIS-3D scan, on both platforms. Each
// must reach the goal without touching a rock above 1 m/s. The rates over the
// whole family are the experiment's (docs/results/offroad/), not this test's.
// Native build only: under ASan a simulated second costs ~18 s.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "app/sim/experiment.hpp"
#include "app/sim/pipeline.hpp"
#include "app/sim/sil.hpp"
#include "app/sim/trial_source.hpp"
#include "sanitized.hpp"
#include "shared_data.hpp"

namespace ramp::sim {
namespace {

using ::ramp::test::kSanitized;

struct FamilyTrial {
  std::uint64_t seed;
  const char* covers;         // what the sampled scenario is (sample-family --seed N)
  bool needs_shared = false;  // the scan kind reads ../shared/data in place
};

void PrintTo(const FamilyTrial& t, std::ostream* os) { *os << "seed " << t.seed; }

class FamilySample : public ::testing::TestWithParam<FamilyTrial> {};

TEST_P(FamilySample, Ramp60ReachesTheGoalWithoutARockHitAboveOneMetrePerSecond) {
  if (kSanitized) GTEST_SKIP() << "whole physics trials: native build only";
  const FamilyTrial& t = GetParam();
  if (t.needs_shared) RAMP_REQUIRE_SHARED("data/ground/rellis3d/000001.bin");
  const TrialSource source(
      "", std::string(RAMP_SOURCE_DIR) + "/config/scenarios/families/offroad.yaml");
  const TrialSetup setup = source.at(t.seed);
  ASSERT_TRUE(setup.feasibility.feasible) << setup.feasibility.reason;
  const app::Settings robot =
      app::load_settings_file(std::string(RAMP_SOURCE_DIR) + "/" + setup.scenario.robot_config);
  const TrialResult r =
      run_trial(setup.scenario, pipeline_settings(robot, "ramp60", default_alpha_scale(robot)),
                t.seed, "ramp60", RAMP_SOURCE_DIR);
  std::printf("%s (%s)\n", trial_line(r).c_str(), t.covers);
  EXPECT_EQ(r.report.outcome, Outcome::kGoal)
      << kOutcomeNames[static_cast<std::size_t>(r.report.outcome)].first << ": " << t.covers;
  if (r.report.outcome == Outcome::kCollision) {
    EXPECT_LE(r.report.impact_speed_mps, 1.0) << t.covers;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Offroad, FamilySample,
    ::testing::ValuesIn(std::vector<FamilyTrial>{
        {2, "Warthog, hill 10-35 deg approached at -26 deg, goal 7.4 m off the centre line"},
        {15, "Warthog, hill approached at +22 deg"},
        {19, "Warthog, hill, goal 6 m off the centre line"},
        {6, "Warthog, traverse across a 15 deg side slope"},
        {29, "Husky, traverse across a side slope, start at -13 deg"},
        {9, "Warthog, ditch approached at -22 deg"},
        {4, "Warthog, saddle between two hills"},
        {27, "Warthog, saddle approached at -27 deg"},
        {1, "Warthog, rough ground on a hill, approached at -22 deg"},
        {11, "Husky, hill"},
        {30, "Husky, ditch approached at -30 deg among rocks (stood there at noise 0.8 m/s)"},
        {5, "Husky, the real RELLIS-3D scan", true},
        {35, "Warthog, the real RELLIS-3D scan", true},
    }));

}  // namespace
}  // namespace ramp::sim
