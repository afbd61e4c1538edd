// The rollout kernel's stages one at a time (core/src/plan/kernel/): the
// motion model integrates an arc, the noise is a function of its counter and
// bounded, the hazard stage flags what the rules say, the stop probe finds a
// blocked cell on the braking path, the objective sums equation (1)'s terms
// as docs/planner.md writes them.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "kernel/kernel_config.hpp"
#include "kernel/kernel_math.hpp"
#include "kernel/lane_block.hpp"
#include "kernel/stage_hazards.hpp"
#include "kernel/stage_motion.hpp"
#include "kernel/stage_noise.hpp"
#include "kernel/stage_objective.hpp"
#include "kernel/stage_stop_probe.hpp"

namespace ramp::core::plan_detail {
namespace {

constexpr float kPi = 3.14159265f;

// A 20 x 10 grid of 1 m known cells; the start is the centre of cell (2, 5),
// facing +x.
struct Grid {
  std::vector<std::uint32_t> cells = std::vector<std::uint32_t>(200, 0u);
  KernelConfig cfg;
  KernelCycle cyc;

  Grid() {
    cyc.map.cells = cells.data();
    cyc.map.stride = 20;
    cyc.map.col0 = 2.5f;
    cyc.map.row0 = 5.5f;
    cyc.map.col_max = 19.0f;
    cyc.map.row_max = 9.0f;
  }
  // The cell x m ahead of the start.
  std::uint32_t& ahead(int x_m) { return cells[5 * 20 + 2 + x_m]; }
};

std::uint32_t kind_bits(CellKind k) { return static_cast<std::uint32_t>(k); }

// A heading cell whose ascent points along yaw (in the map's 10-bit code).
std::uint32_t heading_cell(float ascent_yaw_rad) {
  const auto code = static_cast<std::uint32_t>(std::lround(ascent_yaw_rad / kCellYawUnitRad));
  return kCellHeadingBit | (code << kCellYawShift);
}

template <int L>
void start_lanes(const KernelConfig& cfg, const KernelCycle& cyc, LaneBlock<L>& b, int k0) {
  for (int i = 0; i < L; ++i) {
    MotionStage<L, true, kRuleCrest>::start_lane(cfg, cyc, b, k0, i);
    NoiseStage<L, true>::start_lane(cfg, b, k0, i);
  }
}

TEST(KernelMotion, ConstantWheelSpeedsDriveTheArc) {
  Grid g;
  g.cfg.dt_s = 0.05f;
  g.cfg.inv_track_m = 1.0f / 1.65f;
  g.cfg.max_dv_mps = 100.0f;
  using Motion = MotionStage<1, false, 0u>;
  LaneBlock<1> b;
  Motion::start_lane(g.cfg, g.cyc, b, 0, 0);
  const Wheels u{1.0f, 2.0f};
  for (int t = 0; t < 40; ++t) Motion::move(g.cfg, b, 0, Motion::limit(g.cfg, b, 0, u));
  const double v = 1.5, w = 1.0 / 1.65, time_s = 2.0, r = v / w;
  EXPECT_NEAR(b.motion.x[0], r * std::sin(w * time_s), 1e-3);
  EXPECT_NEAR(b.motion.y[0], r * (1.0 - std::cos(w * time_s)), 1e-3);
  EXPECT_NEAR(b.motion.yaw[0], w * time_s, 1e-5);
  EXPECT_NEAR(std::atan2(b.motion.s[0], b.motion.c[0]), w * time_s, 1e-5);
  EXPECT_NEAR(b.motion.c[0] * b.motion.c[0] + b.motion.s[0] * b.motion.s[0], 1.0, 1e-5);
}

TEST(KernelMotion, WheelLimitsBoundTheStep) {
  Grid g;
  g.cfg.max_dv_mps = 0.2f;
  g.cfg.max_wheel_mps = 1.0f;
  g.cfg.max_brake_dv_mps = 0.5f;
  LaneBlock<1> b;
  MotionStage<1, false, 0u>::start_lane(g.cfg, g.cyc, b, 0, 0);
  // Acceleration: from rest at most max_dv a step.
  Wheels a = MotionStage<1, false, 0u>::limit(g.cfg, b, 0, {5.0f, -5.0f});
  EXPECT_FLOAT_EQ(a.left, 0.2f);
  EXPECT_FLOAT_EQ(a.right, -0.2f);
  // Braking at its own step (kRuleBraking), never past zero; the speed limit.
  b.motion.vl[0] = 2.0f;
  b.motion.vr[0] = 0.9f;
  b.hazard.brake_dv[0] = 0.5f;
  a = MotionStage<1, false, kRuleBraking>::limit(g.cfg, b, 0, {-3.0f, 3.0f});
  EXPECT_FLOAT_EQ(a.left, 1.0f);  // 2.0 - 0.5, then the 1 m/s limit
  EXPECT_FLOAT_EQ(a.right, 1.0f);
  b.motion.vl[0] = 0.3f;
  a = MotionStage<1, false, kRuleBraking>::limit(g.cfg, b, 0, {-3.0f, 0.9f});
  EXPECT_FLOAT_EQ(a.left, 0.0f);                                 // braking stops at zero
  EXPECT_FLOAT_EQ(wheel_step(g.cfg, 0.0f, -3.0f, 0.5f), -0.2f);  // then accelerates
}

TEST(KernelNoise, DeterministicPerCounterAndBounded) {
  Grid g;
  g.cfg.noise_std_mps = 0.8f;
  g.cfg.noise_knot_steps = 4;
  g.cfg.straight_lanes_of_64 = 8;
  g.cfg.key0 = 11;
  g.cyc.iteration = 3;
  using Noise = NoiseStage<64, true>;
  LaneBlock<64> a, b, c;
  start_lanes(g.cfg, g.cyc, a, 0);
  start_lanes(g.cfg, g.cyc, b, 0);
  Noise::start(g.cfg, g.cyc, a, 0);
  Noise::start(g.cfg, g.cyc, b, 0);
  EXPECT_EQ(std::memcmp(&a.noise, &b.noise, sizeof a.noise), 0);
  KernelCycle next = g.cyc;
  next.iteration = 4;
  start_lanes(g.cfg, next, c, 0);
  Noise::start(g.cfg, next, c, 0);
  EXPECT_NE(std::memcmp(&a.noise.left1, &c.noise.left1, sizeof a.noise.left1), 0);
  for (int i = 0; i < 64; ++i) {
    EXPECT_LE(std::abs(a.noise.left0[i]), 3.47f * 0.8f);
    EXPECT_LE(std::abs(a.noise.right1[i]), 3.47f * 0.8f);
  }
  // The mean (k = 0) and the stop (k = 1) take none; straight lanes one for both wheels.
  EXPECT_EQ(a.noise.left0[0], 0.0f);
  EXPECT_EQ(a.noise.right1[1], 0.0f);
  EXPECT_EQ(a.noise.left0[5], a.noise.right0[5]);
  EXPECT_NE(a.noise.left0[9], a.noise.right0[9]);
  // Linear between knots; at a knot the next pair.
  const float frac = Noise::step(g.cfg, g.cyc, a, 0, 2);
  EXPECT_FLOAT_EQ(frac, 0.5f);
  EXPECT_NEAR(Noise::at(a, 20, frac).left, 0.5f * (a.noise.left0[20] + a.noise.left1[20]), 1e-6);
  const float knot1 = a.noise.left1[20];
  EXPECT_EQ(Noise::step(g.cfg, g.cyc, a, 0, 4), 0.0f);
  EXPECT_EQ(a.noise.left0[20], knot1);
  EXPECT_EQ(Noise::at(a, 20, 0.0f).left, knot1);
}

// Lane 0 moved to x m ahead, then judged at wheel speeds u.
std::uint32_t judge_at(Grid& g, LaneBlock<1>& b, float x_m, float yaw, Wheels u) {
  using Hazards = HazardStage<1, kRuleBraking>;
  MotionStage<1, false, 0u>::start_lane(g.cfg, g.cyc, b, 0, 0);
  Hazards::start_lane(g.cfg, g.cyc, b, 0, Hazards::start(g.cfg, g.cyc));
  b.motion.x[0] = x_m;
  b.motion.yaw[0] = yaw;
  const Twist tw{0.5f * (u.left + u.right), (u.right - u.left) * g.cfg.inv_track_m};
  Hazards::judge(g.cfg, g.cyc, b, 0, u, tw);
  return b.hazard.violations[0];
}

TEST(KernelHazards, FlagsWhatTheRulesSay) {
  Grid g;
  g.cfg.heading_limit_rad = 30.0f * kPi / 180.0f;
  g.cfg.heading_rules = 1;
  g.cfg.tip_limit = 1.0f;
  g.cfg.max_brake_dv_mps = 0.25f;
  g.cfg.downhill_brake_dv_mps = 0.05f;
  g.ahead(3) = kind_bits(CellKind::kBlocked);
  g.ahead(4) = kind_bits(CellKind::kTooSteep);
  g.ahead(6) = heading_cell(0.0f);
  LaneBlock<1> b;
  const Wheels straight{1.0f, 1.0f};
  EXPECT_EQ(judge_at(g, b, 1.0f, 0.0f, straight), 0u);
  EXPECT_EQ(judge_at(g, b, 3.0f, 0.0f, straight), kViolationBlocked);
  EXPECT_EQ(judge_at(g, b, 4.0f, 0.0f, straight), kViolationTooSteep);
  // Tip: |v omega| = 1.5 * 1 over the bound.
  EXPECT_EQ(judge_at(g, b, 1.0f, 0.0f, {1.0f, 2.0f}), kViolationTip);
  // On the slope: along the fall line, up or down, is allowed; 40 deg off is not.
  EXPECT_EQ(judge_at(g, b, 6.0f, 0.1f, straight), 0u);
  EXPECT_EQ(judge_at(g, b, 6.0f, 40.0f * kPi / 180.0f, straight), kViolationHeading);
  EXPECT_EQ(judge_at(g, b, 6.0f, kPi - 0.1f, straight), 0u);
  // ... where it brakes at the downhill limit, driving down.
  EXPECT_FLOAT_EQ(b.hazard.brake_dv[0], 0.05f);
  judge_at(g, b, 6.0f, 0.1f, straight);
  EXPECT_FLOAT_EQ(b.hazard.brake_dv[0], 0.25f);
  g.cfg.heading_rules = 0;
  EXPECT_EQ(judge_at(g, b, 6.0f, 40.0f * kPi / 180.0f, straight), 0u);
}

TEST(KernelStopProbe, FindsABlockedCellOnTheBrakingPath) {
  Grid g;
  g.ahead(3) = kind_bits(CellKind::kBlocked);
  LaneBlock<1> b;
  const auto probe_at = [&](float v_mps) {
    MotionStage<1, false, 0u>::start_lane(g.cfg, g.cyc, b, 0, 0);
    b.motion.vl[0] = b.motion.vr[0] = v_mps;
    b.hazard.inv_two_decel[0] = 0.5f;  // 1 m/s^2: stops in v^2 / 2
    b.hazard.corner_lead[0] = 0.0f;
    b.hazard.violations[0] = 0u;
    StopProbeStage<1>::probe(g.cfg, g.cyc, b);
    return b.hazard.violations[0];
  };
  EXPECT_EQ(probe_at(3.0f), kViolationNoStop);  // 4.5 m: through the cell 2.5-3.5 m ahead
  EXPECT_EQ(probe_at(2.0f), 0u);                // 2 m: short of it
  EXPECT_EQ(probe_at(-3.0f), 0u);               // backing: the path runs behind
  g.cfg.stop_reaction_s = 0.5f;                 // 1 m more at 2 m/s: reaches it
  EXPECT_EQ(probe_at(2.0f), kViolationNoStop);
  EXPECT_TRUE(StopProbeStage<1>::due(g.cfg, kStopProbeSteps - 1));
  EXPECT_FALSE(StopProbeStage<1>::due(g.cfg, 0));
  g.cfg.stop_checks = 0;
  EXPECT_FALSE(StopProbeStage<1>::due(g.cfg, kStopProbeSteps - 1));
}

// Four states 1 m apart along +x at 1 m/s, the second and third unknown, the
// goal 10 m ahead (not reached); dt = 1 s.
template <CostKind kCost>
CostTerms drive_four(Grid& g) {
  g.cfg.steps = 4;
  g.cfg.dt_s = 1.0f;
  g.cyc.goal_x = 10.0f;
  using Objective = ObjectiveStage<kCost, 1>;
  LaneBlock<1> b;
  MotionStage<1, false, 0u>::start_lane(g.cfg, g.cyc, b, 0, 0);
  Objective::start_lane(g.cfg, b, 0, Objective::start(g.cfg, g.cyc, 0u));
  const CellKind kinds[] = {CellKind::kKnown, CellKind::kUnknown, CellKind::kUnknown,
                            CellKind::kKnown};
  for (int t = 1; t <= 4; ++t) {
    b.motion.x[0] = static_cast<float>(t);
    Objective::observe(g.cfg, g.cyc, b, 0, t, static_cast<float>(t), kind_bits(kinds[t - 1]), 1.0f);
  }
  return Objective::finish(g.cfg, g.cyc, b, 0);
}

TEST(KernelObjective, SumsTheTermsOfEquationOne) {
  Grid g;
  const float gamma = 2.0f, beta = 0.9f, alpha = 3.0f, inv_s2 = 0.25f;
  g.cfg.stretch_price = {0.0f, gamma};
  g.cfg.ttr_price = {0.0f, gamma};
  g.cfg.beta = beta;
  g.cfg.alpha = alpha;
  g.cfg.inv_s2 = inv_s2;  // the literal reading: phi = d^2 / s^2
  g.cfg.goal_r2 = 1.0f;
  const CostTerms c = drive_four<CostKind::kRamp>(g);
  // One transition, at t_1 = 2 s from x = 2 (8 m to go): (1 - beta) [gamma t_1^2 + phi].
  EXPECT_FLOAT_EQ(c.first, (1.0f - beta) * (gamma * 4.0f + 64.0f * inv_s2));
  // Not reached: TTR is the horizon, phi at its end (6 m to go).
  EXPECT_FLOAT_EQ(c.ttr_s, 4.0f);
  EXPECT_FLOAT_EQ(c.second, beta * (gamma * 16.0f + 36.0f * inv_s2));
  // alpha times the mean speed over the two unknown states.
  EXPECT_FLOAT_EQ(c.third, alpha * 1.0f);
  // The min-time baseline: gamma T^2 plus phi at the horizon's end.
  const CostTerms m = drive_four<CostKind::kMinTime>(g);
  EXPECT_FLOAT_EQ(m.first + m.third, 0.0f);
  EXPECT_FLOAT_EQ(m.second, gamma * 16.0f + 36.0f * inv_s2);
}

TEST(KernelObjective, ReachingTheGoalStopsTheClock) {
  Grid g;
  g.cfg.ttr_price = {1.0f, 0.0f};  // gamma t with gamma = 1
  g.cfg.inv_s2 = 1.0f;
  g.cfg.goal_r2 = 49.0f;  // reached at x = 3 (7 m to go), t = 3 s
  const CostTerms m = drive_four<CostKind::kMinTime>(g);
  EXPECT_FLOAT_EQ(m.ttr_s, 3.0f);
  EXPECT_FLOAT_EQ(m.second, 3.0f + 36.0f);  // the min-time cost-to-go is from the horizon's end
}

// clampf is fminf(fmaxf(v, lo), hi) to the bit on every input (NaN, -0 and
// +0, infinities, values on a bound, seeded random ones), and the map read's
// clamp sends a NaN position to the first cell instead of past the grid.
TEST(KernelMath, ClampsKeepTheLibraryAnswers) {
  const auto bits = [](float f) { return std::bit_cast<std::uint32_t>(f); };
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<float> values = {nan, -0.0f, 0.0f, INFINITY, -INFINITY, -1.0f, 1.0f, 2.0f, 0.5f};
  std::mt19937 rng(28);
  std::uniform_real_distribution<float> any(-3.0f, 3.0f);
  for (int k = 0; k < 200; ++k) values.push_back(any(rng));
  const std::vector<std::pair<float, float>> bounds = {
      {-1.0f, 2.0f}, {0.0f, 1.0f}, {-1.0f, -0.0f}, {-0.0f, 0.0f}, {0.5f, 0.5f}};
  for (const auto& [lo, hi] : bounds) {
    for (const float v : values) {
      volatile float vv = v;  // the library's answer at run time, not folded by the compiler
      const float library = fminf(fmaxf(vv, lo), hi);
      EXPECT_EQ(bits(clampf(v, lo, hi)), bits(library)) << v << " in [" << lo << ", " << hi << "]";
    }
  }
  EXPECT_EQ(clamp_index(nan, 0.0f, 9.0f), 0.0f);
  EXPECT_EQ(clamp_index(-4.0f, 0.0f, 9.0f), 0.0f);
  EXPECT_EQ(clamp_index(12.0f, 0.0f, 9.0f), 9.0f);
  EXPECT_EQ(clamp_index(3.5f, 0.0f, 9.0f), 3.5f);
}

}  // namespace
}  // namespace ramp::core::plan_detail
