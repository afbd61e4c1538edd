// RAMP's unknown-space behaviour with the shipped reading of equation (1)
// (docs/planner.md, "Readings of equation (1)"), on the constructed maps of
// plan_scenarios.hpp: fast in known free space (within 20% of P1), slow in
// unknown space (<= 0.6 of its own known-space speed at alpha 60), slower as
// alpha rises, goals inside unknown space reached, the goal distance beyond
// the horizon irrelevant, P1 unaffected by alpha. Speeds are asserted as
// ranges around the values of the documented table (same seeds, same plans).
#include <gtest/gtest.h>

#include <cstdio>

#include "plan_scenarios.hpp"

namespace ramp::core {
namespace {

using test::kCruising;
using test::make_scenario;
using test::ScenarioId;
using test::SpeedStats;

constexpr CostReading kShipped = CostReading::kLinearTtr;

SpeedStats plan(ScenarioId id, Pipeline pipeline, double alpha, bool cruising = kCruising,
                int samples = 0) {
  const test::Scenario sc = make_scenario(id);
  PlannerParams p = test::scenario_params(pipeline, kShipped, alpha);
  if (samples > 0) p.samples = samples;
  const SpeedStats s = test::plan_scenario(sc, p, cruising);
  std::printf("%-20s %-4s alpha %2.0f %s K %d: known %.2f (%d) unknown %.2f (%d) goal %s\n",
              sc.name, pipeline == Pipeline::kP1 ? "p1" : "ramp", alpha,
              cruising ? "cruising" : "rest", p.samples, s.mean_known_mps, s.known,
              s.mean_unknown_mps, s.unknown, s.reaches_goal ? "reached" : "not reached");
  return s;
}

// Known-space speed within 20% of P1's, unknown-space speed at most 0.6 of
// its own known-space speed, and the alpha ordering 25 -> 60 -> 75.
void expect_paper_behaviour(ScenarioId id) {
  const SpeedStats p1 = plan(id, Pipeline::kP1, 60.0);
  const SpeedStats a25 = plan(id, Pipeline::kRamp, 25.0);
  const SpeedStats a60 = plan(id, Pipeline::kRamp, 60.0);
  const SpeedStats a75 = plan(id, Pipeline::kRamp, 75.0);
  EXPECT_GT(p1.mean_known_mps, 4.5f);
  EXPECT_GT(p1.mean_unknown_mps, 4.5f);  // P1: unknown is free space
  for (const SpeedStats* s : {&a25, &a60, &a75}) {
    EXPECT_GE(s->mean_known_mps, 0.8f * p1.mean_known_mps);
    EXPECT_GT(s->unknown, 20);  // it does go on into the unknown space
  }
  EXPECT_LE(a60.mean_unknown_mps, 0.6f * a60.mean_known_mps);
  EXPECT_GT(a60.mean_unknown_mps, 1.0f);  // slow, not stopped
  EXPECT_GT(a25.mean_unknown_mps, a60.mean_unknown_mps + 0.5f);
  EXPECT_GT(a60.mean_unknown_mps, a75.mean_unknown_mps + 0.1f);
}

TEST(UnknownSpace, EdgeAcrossThePath) { expect_paper_behaviour(ScenarioId::kEdge); }

TEST(UnknownSpace, KnownCorridorIntoUnknown) { expect_paper_behaviour(ScenarioId::kCorridor); }

// Known-space speed does not depend on how far beyond the horizon the goal is
// (phi is the time-to-go: linear in the distance, so its slope is the same).
TEST(UnknownSpace, GoalBeyondTheHorizonDoesNotChangeKnownSpaceSpeed) {
  const SpeedStats near = plan(ScenarioId::kEdge, Pipeline::kRamp, 60.0);
  const SpeedStats far = plan(ScenarioId::kEdgeGoalFar, Pipeline::kRamp, 60.0);
  EXPECT_NEAR(near.mean_known_mps, far.mean_known_mps, 0.2f);
  EXPECT_NEAR(near.mean_unknown_mps, far.mean_unknown_mps, 0.2f);
}

// Unknown patches with known space around them: RAMP either drives round
// them in known space or crosses them slowly; never at known-space speed.
// (From rest with K = 2048: at K = 1024 / 40 iterations the crossing is not
// converged, 2.83 m/s against 2.42 at K = 2048 and 2.30 at `ramp plan`'s 8192 / 50.)
TEST(UnknownSpace, UnknownPatchesInsideKnownSpace) {
  constexpr int kRestSamples = 2048;
  for (bool cruising : {true, false}) {
    const int samples = cruising ? 0 : kRestSamples;
    const SpeedStats p1 = plan(ScenarioId::kPatches, Pipeline::kP1, 60.0, cruising, samples);
    const SpeedStats ramp = plan(ScenarioId::kPatches, Pipeline::kRamp, 60.0, cruising, samples);
    EXPECT_GE(ramp.mean_known_mps, 0.8f * p1.mean_known_mps);
    if (ramp.unknown > 0) EXPECT_LE(ramp.mean_unknown_mps, 0.6f * ramp.mean_known_mps);
    EXPECT_GT(p1.unknown, 20);  // P1 drives straight through them
  }
}

// The goal 6 m inside the unknown space: fast to the edge, then slow to the
// goal, slower as alpha rises, and reached at every alpha (the TTR price is linear, so alpha
// weighs against beta gamma per second, not 2 beta gamma TTR).
void expect_goal_in_unknown_approached_slowly(bool cruising) {
  const SpeedStats p1 = plan(ScenarioId::kGoalInUnknown, Pipeline::kP1, 60.0, cruising);
  const SpeedStats a25 = plan(ScenarioId::kGoalInUnknown, Pipeline::kRamp, 25.0, cruising);
  const SpeedStats a60 = plan(ScenarioId::kGoalInUnknown, Pipeline::kRamp, 60.0, cruising);
  const SpeedStats a75 = plan(ScenarioId::kGoalInUnknown, Pipeline::kRamp, 75.0, cruising);
  EXPECT_GT(p1.mean_unknown_mps, 4.5f);
  for (const SpeedStats* s : {&a25, &a60, &a75}) {
    EXPECT_TRUE(s->reaches_goal);
    EXPECT_GE(s->mean_known_mps, 0.8f * p1.mean_known_mps);
    EXPECT_GT(s->unknown, 20);
  }
  EXPECT_LE(a60.mean_unknown_mps, 0.6f * a60.mean_known_mps);
  EXPECT_GT(a60.mean_unknown_mps, 1.0f);
  EXPECT_GT(a25.mean_unknown_mps, a60.mean_unknown_mps + 0.4f);
  EXPECT_GT(a60.mean_unknown_mps, a75.mean_unknown_mps + 0.05f);
}

TEST(UnknownSpace, GoalInsideUnknownSpaceIsApproachedSlowlyCruising) {
  expect_goal_in_unknown_approached_slowly(kCruising);
}

TEST(UnknownSpace, GoalInsideUnknownSpaceIsApproachedSlowlyFromRest) {
  expect_goal_in_unknown_approached_slowly(!kCruising);
}

// The map: at rest, unknown space 0.5 m behind the robot and from
// 24 m ahead, goal 64 m ahead. RAMP at alpha 60 is as fast as P1 in the known
// space (within 20%) and slow in the unknown (without the cold start the plan
// backed into the unknown behind first: 0.67 of P1's known-space speed).
TEST(UnknownSpace, FromRestWithUnknownSpaceBehind) {
  const SpeedStats p1 = plan(ScenarioId::kEdgeUnknownBehind, Pipeline::kP1, 60.0, !kCruising);
  const SpeedStats ramp = plan(ScenarioId::kEdgeUnknownBehind, Pipeline::kRamp, 60.0, !kCruising);
  EXPECT_GT(p1.mean_known_mps, 4.5f);
  EXPECT_GE(ramp.mean_known_mps, 0.8f * p1.mean_known_mps);
  EXPECT_LE(ramp.mean_unknown_mps, 0.6f * ramp.mean_known_mps);
}

TEST(UnknownSpace, GoalInKnownSpaceIsReachedAsFastAsP1) {
  const SpeedStats p1 = plan(ScenarioId::kGoalInKnown, Pipeline::kP1, 60.0);
  const SpeedStats ramp = plan(ScenarioId::kGoalInKnown, Pipeline::kRamp, 60.0);
  EXPECT_TRUE(p1.reaches_goal);
  EXPECT_TRUE(ramp.reaches_goal);
  EXPECT_EQ(ramp.unknown, 0);
  EXPECT_GE(ramp.mean_known_mps, 0.8f * p1.mean_known_mps);
  EXPECT_NEAR(ramp.time_to_reach_s, p1.time_to_reach_s, 0.5f);
}

// The robot cruising 10 m before the edge, the goal 25 m past it: within the
// horizon's reach at speed, as on hill30's crest (the goal 25 m past it). With linear_ttr a rollout
// that gets there earlier saves beta gamma per second, more than the progress the same second is
// worth to one that does not get there, so the unknown speed jumps when the goal comes within
// reach; known_ttr credits the time to reach only along known space, so the unknown speed stays
// where it is with the goal beyond the horizon (docs/planner.md "The goal within reach").
TEST(UnknownSpace, GoalWithinReachThroughUnknownSpaceKeepsTheUnknownSpeed) {
  const auto plan_with = [](CostReading reading, double goal_x) {
    test::Scenario sc = make_scenario(ScenarioId::kEdge);
    sc.start.x_m = test::kEdgeX - 10.0;
    sc.goal.x_m = goal_x;
    const SpeedStats s =
        test::plan_scenario(sc, test::scenario_params(Pipeline::kRamp, reading, 60.0), kCruising);
    std::printf("goal x %.0f reading %d: known %.2f (%d) unknown %.2f (%d) goal %s\n", goal_x,
                static_cast<int>(reading), s.mean_known_mps, s.known, s.mean_unknown_mps, s.unknown,
                s.reaches_goal ? "reached" : "not reached");
    return s;
  };
  constexpr double kWithinReach = test::kEdgeX + 25.0;
  const SpeedStats linear = plan_with(CostReading::kLinearTtr, kWithinReach);
  const SpeedStats known = plan_with(CostReading::kKnownTtr, kWithinReach);
  const SpeedStats beyond = plan_with(CostReading::kKnownTtr, 200.0);
  EXPECT_TRUE(linear.reaches_goal);
  EXPECT_FALSE(known.reaches_goal);  // through unknown space: priced by progress
  EXPECT_GT(linear.mean_unknown_mps, known.mean_unknown_mps + 1.0f);
  EXPECT_NEAR(known.mean_unknown_mps, beyond.mean_unknown_mps, 0.3f);
  EXPECT_LE(known.mean_unknown_mps, 0.6f * known.mean_known_mps);
  EXPECT_GT(known.mean_unknown_mps, 1.0f);
  EXPECT_GT(known.unknown, 20);
}

// P1 has no alpha in its cost: the same plan whatever alpha says.
TEST(UnknownSpace, P1IsUnaffectedByAlpha) {
  const SpeedStats a = plan(ScenarioId::kEdge, Pipeline::kP1, 25.0);
  const SpeedStats b = plan(ScenarioId::kEdge, Pipeline::kP1, 75.0);
  EXPECT_EQ(a.mean_known_mps, b.mean_known_mps);
  EXPECT_EQ(a.mean_unknown_mps, b.mean_unknown_mps);
  EXPECT_EQ(a.final_x_m, b.final_x_m);
}

}  // namespace
}  // namespace ramp::core
