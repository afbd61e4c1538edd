// summary.md from trials.csv (so a merge of shards and a single run give the
// same table), and the figures (figures.py, matplotlib) when python3 has it.
#pragma once

#include <string>
#include <vector>

namespace ramp::sim {

inline constexpr const char* kTrialsHeader =
    "scenario,pipeline,seed,outcome,time_to_goal_s,avg_speed_mps,max_speed_mps,avg_known_mps,"
    "avg_unknown_mps,min_rock_clearance_m,impact_speed_mps,hit,max_roll_deg,max_pitch_deg,"
    "plan_ms_median,plan_ms_max,map_ms_median,map_ms_max,sim_s,wall_s";
// Then: feasibility.hpp's judgement (1 / 0, and why; empty in HIL), where the
// trial ended (the trace's last point), and one f_<dimension> column a
// sampled dimension of a family.
inline constexpr const char* kTrialsFeasibilityHeader =
    "feasible,feasibility,end_x_m,end_y_m,stand_reason";

// The table for the pipelines in order, over the feasible trials (the
// infeasible ones in a table apart); also returned.
std::string write_summary(const std::string& dir, const std::string& scenario,
                          const std::vector<std::string>& pipelines);
// Summary, factors.md when the trials have a family's factors (factors.hpp),
// then the figures (a message when python3-matplotlib is missing).
void finish_outputs(const std::string& dir, const std::string& scenario,
                    const std::vector<std::string>& pipelines, bool figures);

}  // namespace ramp::sim
