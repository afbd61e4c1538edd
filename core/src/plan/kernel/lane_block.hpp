// The state of one block of L rollouts, structure of arrays: each statement of
// a step is one loop over lanes that clang turns into AVX-512 / NEON code. One
// part per stage; a stage writes its own part and reads the others'.
#pragma once

#include <cstdint>

namespace ramp::core::plan_detail {

// The body (motion stage): pose relative to the start, heading as a unit
// vector, wheel speeds, and how each lane takes the mean.
template <int L>
struct MotionLanes {
  float x[L], y[L], c[L], s[L], yaw[L], vl[L], vr[L];
  float mean_scale[L];  // 0: the lane ignores the mean (k = 1, a full stop)
  float straight[L];    // 1: driven straight (one noise, both wheels at their mean)
};

// The sampling noise (noise stage): the knots either side of this step.
template <int L>
struct NoiseLanes {
  float sigma[L];
  float left0[L], left1[L], right0[L], right1[L];
};

// What the risk rules remember from the state before (hazard stage).
template <int L>
struct HazardLanes {
  float dev_before[L];           // |heading deviation| of the state before, 0 off heading cells
  float slope_lock[L];           // 1: the heading rules hold at this state, inside the band
  std::int32_t turning_back[L];  // 1 from a state outside the heading band while closing on it
  float corner_before[L];        // the state before's corner distance (all four), cells^2
  float corner_lead[L];          // this state's leading corners' distance, for the braking path
  float brake_dv[L];             // this state's braking step: down a slope, the downhill one
  float inv_two_decel[L];        // ... and its braking distance's 1 / 2b
  std::uint32_t violations[L];   // kViolation* bits broken so far
};

// Per-lane bookkeeping of equation (1) and of the min-time baseline (objective stage).
template <int L>
struct CostLanes {
  std::int32_t in_unknown[L];
  std::int32_t reached[L];
  std::int32_t enter_step[L];     // t_i of the open unknown stretch, in steps
  std::int32_t transitions[L];    // m
  std::int32_t unknown_steps[L];  // sum f (t'_i - t_i)
  std::int32_t unknown_ttr[L];    // unknown states with t <= TTR (the cut denominator)
  float last_exit_s[L];           // t'_{i-1}; t'_0 = 0
  float transition_sum[L];        // sum [gamma (t_i - t'_{i-1})^2 + phi(x_{t_i})], t_i <= TTR
  float unknown_speed_sum[L];     // sum |v_t| over unknown states, t <= TTR
  float ttr_s[L];
  float phi_ttr[L];
};

template <int L>
struct LaneBlock {
  MotionLanes<L> motion;
  NoiseLanes<L> noise;
  HazardLanes<L> hazard;
  CostLanes<L> cost;
};

}  // namespace ramp::core::plan_detail
