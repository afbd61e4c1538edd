#include "app/sim/trial_files.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "app/sim/family.hpp"
#include "app/sim/summary.hpp"

namespace ramp::sim {
namespace {

const char* outcome_name(Outcome o) {
  return kOutcomeNames[static_cast<std::size_t>(o)].first.data();
}

std::string num(double v, int digits = 3) {
  if (!std::isfinite(v)) return "";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

// A trials.csv cell from free text: no separator, no line break.
std::string cell(std::string s) {
  for (char& c : s) {
    if (c == ',' || c == '\n' || c == '\r') c = ';';
  }
  return s;
}

}  // namespace

std::string trial_line(const TrialResult& r) {
  const auto& o = r.report;
  const double sim_s = r.trace.empty() ? 0.0 : r.trace.back().t_s;
  std::ostringstream s;
  s << r.scenario << " " << r.pipeline << " seed " << r.seed << ": " << outcome_name(o.outcome)
    << " at " << num(o.t_s, 2) << " s";
  if (o.outcome == Outcome::kCollision) s << " (" << num(o.impact_speed_mps, 2) << " m/s)";
  if (o.outcome == Outcome::kStuck || o.outcome == Outcome::kTimeout ||
      o.outcome == Outcome::kInvalid) {
    s << " [" << r.stand_reason << "]";
  }
  s << ", avg " << num(r.avg_speed_mps, 2) << " m/s, max " << num(r.max_speed_mps, 2)
    << " m/s, closest rock " << num(o.min_rock_clearance_m, 2) << " m; " << num(sim_s, 1)
    << " s simulated in " << num(r.wall_s, 1) << " s wall (" << num(sim_s / r.wall_s, 2)
    << "x real time)";
  return s.str();
}

std::string trials_csv_header(const std::vector<std::string>& factor_names) {
  std::string h = std::string(kTrialsHeader) + "," + kTrialsFeasibilityHeader;
  for (const auto& name : factor_names) h += "," + factor_column(name);
  return h;
}

std::string trials_csv_row(const TrialResult& r, const TrialSetup* setup,
                           const std::vector<std::string>& factor_names) {
  std::ostringstream f;
  const auto& o = r.report;
  const double sim_s = r.trace.empty() ? 0.0 : r.trace.back().t_s;
  f << r.scenario << "," << r.pipeline << "," << r.seed << "," << outcome_name(o.outcome) << ","
    << (o.outcome == Outcome::kGoal ? num(o.t_s) : "") << "," << num(r.avg_speed_mps) << ","
    << num(r.max_speed_mps) << "," << num(r.avg_known_mps) << "," << num(r.avg_unknown_mps) << ","
    << num(o.min_rock_clearance_m) << ","
    << (o.outcome == Outcome::kCollision ? num(o.impact_speed_mps) : "") << ","
    << (o.outcome == Outcome::kCollision ? (o.hit_structure ? "structure" : "rock") : "") << ","
    << num(o.max_roll_deg, 2) << "," << num(o.max_pitch_deg, 2) << "," << num(r.plan_ms_median)
    << "," << num(r.plan_ms_max) << "," << num(r.map_ms_median) << "," << num(r.map_ms_max) << ","
    << num(sim_s, 2) << "," << num(r.wall_s, 2);
  // Feasibility, where the trial ended, then the family's factors.
  f << "," << (setup ? (setup->feasibility.feasible ? "1" : "0") : "") << ","
    << (setup ? cell(setup->feasibility.reason) : "") << ","
    << (r.trace.empty() ? "" : num(r.trace.back().x_m)) << ","
    << (r.trace.empty() ? "" : num(r.trace.back().y_m)) << "," << cell(r.stand_reason);
  for (const auto& name : factor_names) {
    std::string value;
    for (std::size_t k = 0; setup != nullptr && k < setup->factors.size(); ++k) {
      if (setup->factors[k].first == name) value = setup->factors[k].second;
    }
    f << "," << cell(value);
  }
  return f.str();
}

void write_trials_csv(const std::string& path, const std::vector<TrialResult>& rows,
                      const std::vector<const TrialSetup*>& setups,
                      const std::vector<std::string>& factor_names) {
  std::ofstream f(path);
  f << trials_csv_header(factor_names) << "\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    f << trials_csv_row(rows[i], i < setups.size() ? setups[i] : nullptr, factor_names) << "\n";
  }
  if (!f) throw std::runtime_error("cannot write " + path);
}

void write_trace_csv(const std::string& path, const TrialResult& r) {
  std::ofstream f(path);
  f << "t_s,x_m,y_m,speed_mps,known,yaw_deg,status,feasible_samples";
  for (const char* v : core::kViolationNames) f << ",violated_" << v;
  f << "\n";
  for (const auto& p : r.trace) {
    f << num(p.t_s, 2) << "," << num(p.x_m) << "," << num(p.y_m) << "," << num(p.speed_mps) << ","
      << (p.known ? 1 : 0) << "," << num(p.yaw_deg, 1) << ",\"" << app::drive_state_name(p.state)
      << "\"," << p.feasible_samples;
    for (int v : p.violated_samples) f << "," << v;
    f << "\n";
  }
  f << "# obstacles: kind,x_m,y_m,radius_m\n";
  for (const auto& o : r.obstacles) {
    f << "# " << (o.structure ? "structure" : "rock") << "," << num(o.center_m.x()) << ","
      << num(o.center_m.y()) << "," << num(std::max(o.half_m.x(), o.half_m.y())) << "\n";
  }
  f << "# outcome: " << outcome_name(r.report.outcome) << "\n";
}

}  // namespace ramp::sim
