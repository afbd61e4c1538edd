#include "app/sim/summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "app/sim/factors.hpp"
#include "app/sim/install_paths.hpp"
#include "app/sim/stats.hpp"
#include "app/sim/trials_table.hpp"

namespace ramp::sim {
namespace {

struct Tally {
  int n = 0, goal = 0, collision = 0, rock = 0, tip_slide = 0, other = 0;
  std::vector<double> success_speed_mps, time_to_goal_s;
};

std::string pct(int k, int n) { return percent_wilson_95(k, n); }

double number_or_zero(const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  return end != s.c_str() && std::isfinite(v) ? v : 0.0;
}

void count(const TrialsTable& t, std::size_t i, Tally& x) {
  ++x.n;
  const std::string& o = t.at(i, t.column("outcome"));
  if (o == "goal") {
    ++x.goal;
    x.success_speed_mps.push_back(number_or_zero(t.at(i, t.column("avg_speed_mps"))));
    x.time_to_goal_s.push_back(number_or_zero(t.at(i, t.column("time_to_goal_s"))));
  } else if (o == "collision") {
    ++x.collision;
    x.rock += t.at(i, t.column("hit")) == "rock";
  } else if (o == "tip_over" || o == "slide") {
    ++x.tip_slide;
  } else {
    ++x.other;
  }
}

std::string speed_cells(const Tally& x) {
  if (x.success_speed_mps.empty()) return "- | -";
  double s = 0, g = 0;
  for (double v : x.success_speed_mps) s += v;
  for (double v : x.time_to_goal_s) g += v;
  s /= static_cast<double>(x.success_speed_mps.size());
  g /= static_cast<double>(x.time_to_goal_s.size());
  const auto [lo, hi] = bootstrap_mean_95(x.success_speed_mps, 12345);
  char b[128];
  std::snprintf(b, sizeof b, "%.2f [%.2f, %.2f] | %.1f", s, lo, hi, g);
  return b;
}

// Trials no platform could drive (feasibility.hpp): what each pipeline did
// there, outside the rates (a planner that refuses them is not failing).
std::string infeasible_table(const std::map<std::string, Tally>& apart,
                             const std::vector<std::string>& pipelines) {
  std::ostringstream md;
  md << "\nInfeasible trials (tan(steepest slope) >= margin x friction; not in the rates "
        "above):\n\n"
     << "| pipeline | infeasible trials | reached the goal | collision | tip-over / slide | "
        "stuck / timeout |\n|---|---|---|---|---|---|\n";
  for (const auto& p : pipelines) {
    const auto it = apart.find(p);
    const Tally x = it == apart.end() ? Tally{} : it->second;
    md << "| " << p << " | " << x.n << " | " << x.goal << " | " << x.collision << " | "
       << x.tip_slide << " | " << x.other << " |\n";
  }
  return md.str();
}

}  // namespace

std::string write_summary(const std::string& dir, const std::string& scenario,
                          const std::vector<std::string>& pipelines) {
  const TrialsTable t = read_trials_table(dir + "/trials.csv");
  std::map<std::string, Tally> feasible, apart;
  double wall = 0, sim = 0;
  int infeasible = 0, invalid = 0;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const std::string& pipeline = t.at(i, t.column("pipeline"));
    if (std::find(pipelines.begin(), pipelines.end(), pipeline) == pipelines.end()) continue;
    // The bench's outcome (a HIL trial that fell behind real time): neither
    // success nor failure of the robot.
    if (t.at(i, t.column("outcome")) == "invalid") {
      ++invalid;
      continue;
    }
    const bool ok = t.feasible(i);
    infeasible += !ok;
    count(t, i, ok ? feasible[pipeline] : apart[pipeline]);
    sim += number_or_zero(t.at(i, t.column("sim_s")));
    wall += number_or_zero(t.at(i, t.column("wall_s")));
  }
  std::ostringstream md;
  md << "# " << scenario << ": success, collisions, tip-over/slide and speed per pipeline\n\n"
     << "Rates with Wilson 95% intervals; speeds are the mean of the successful trials' average\n"
     << "speed with a percentile-bootstrap 95% interval (2000 resamples, seeded).\n\n"
     << "| pipeline | trials | success | collision (rock) | tip-over / slide | stuck / timeout | "
        "avg speed of successes [m/s] | time to goal [s] |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  for (const auto& p : pipelines) {
    const Tally& x = feasible[p];
    md << "| " << p << " | " << x.n << " | " << pct(x.goal, x.n) << " | " << pct(x.collision, x.n)
       << " (" << x.rock << ") | " << pct(x.tip_slide, x.n) << " | " << pct(x.other, x.n) << " | "
       << speed_cells(x) << " |\n";
  }
  if (infeasible > 0) md << infeasible_table(apart, pipelines);
  if (invalid > 0) {
    md << "\n"
       << invalid
       << " invalid trials (the simulator fell behind real time; not in the rates above).\n";
  }
  char b[160];
  std::snprintf(b, sizeof b,
                "\n%.0f s simulated in %.0f s of trial wall time (summed over the parallel trials; "
                "%.2fx real time per trial).\n",
                sim, wall, wall > 0 ? sim / wall : 0.0);
  md << b;
  std::ofstream(dir + "/summary.md") << md.str();
  return md.str();
}

void finish_outputs(const std::string& dir, const std::string& scenario,
                    const std::vector<std::string>& pipelines, bool figures) {
  std::fputs(write_summary(dir, scenario, pipelines).c_str(), stdout);
  if (!write_factors(dir, scenario, pipelines).empty()) {
    std::ofstream(dir + "/summary.md", std::ios::app)
        << "\nResults by each sampled dimension of the family: factors.md (factors.csv).\n";
    std::printf("results by factor: %s/factors.md\n", dir.c_str());
  }
  if (!figures) return;
  // Debian's interpreter, where python3-matplotlib installs (a pyenv shim
  // earlier on PATH would not see it).
  if (std::system("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") != 0) {
    std::fprintf(stderr,
                 "figures skipped: python3-matplotlib is not installed (apt-get install "
                 "python3-matplotlib)\n");
    return;
  }
  const std::string cmd = std::string("/usr/bin/python3 '") + figures_script() + "' '" + dir + "'";
  if (std::system(cmd.c_str()) != 0) std::fprintf(stderr, "figures failed: %s\n", cmd.c_str());
}

}  // namespace ramp::sim
