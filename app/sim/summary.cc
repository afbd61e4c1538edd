#include "app/sim/summary.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "app/sim/stats.hpp"

namespace ramp::sim {
namespace {

struct Tally {
  int n = 0, goal = 0, collision = 0, rock = 0, tip_slide = 0, other = 0;
  std::vector<double> success_speed_mps, time_to_goal_s;
  double wall_s = 0.0, sim_s = 0.0;
};

std::vector<std::string> cells_of(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::stringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

std::string pct(int k, int n) {
  const auto [lo, hi] = wilson_95(k, n);
  char b[96];
  std::snprintf(b, sizeof b, "%.0f%% [%.0f, %.0f]", n ? 100.0 * k / n : 0.0, 100 * lo, 100 * hi);
  return b;
}

}  // namespace

std::string write_summary(const std::string& dir, const std::string& scenario,
                          const std::vector<std::string>& pipelines) {
  std::ifstream in(dir + "/trials.csv");
  if (!in) throw std::runtime_error("no " + dir + "/trials.csv");
  std::map<std::string, Tally> t;
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    const auto c = cells_of(line);
    if (c.size() < 20) continue;
    Tally& x = t[c[1]];
    ++x.n;
    const std::string& o = c[3];
    if (o == "goal") {
      ++x.goal;
      x.success_speed_mps.push_back(std::stod(c[5]));
      x.time_to_goal_s.push_back(std::stod(c[4]));
    } else if (o == "collision") {
      ++x.collision;
      x.rock += c[11] == "rock";
    } else if (o == "tip_over" || o == "slide") {
      ++x.tip_slide;
    } else {
      ++x.other;
    }
    x.sim_s += std::stod(c[18]);
    x.wall_s += std::stod(c[19]);
  }
  std::ostringstream md;
  md << "# " << scenario << ": success, collisions, tip-over/slide and speed per pipeline\n\n"
     << "Rates with Wilson 95% intervals; speeds are the mean of the successful trials' average\n"
     << "speed with a percentile-bootstrap 95% interval (2000 resamples, seeded).\n\n"
     << "| pipeline | trials | success | collision (rock) | tip-over / slide | stuck / timeout | "
        "avg speed of successes [m/s] | time to goal [s] |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  double wall = 0, sim = 0;
  for (const auto& p : pipelines) {
    const Tally& x = t[p];
    wall += x.wall_s;
    sim += x.sim_s;
    std::string speed = "-", ttg = "-";
    if (!x.success_speed_mps.empty()) {
      double s = 0, g = 0;
      for (double v : x.success_speed_mps) s += v;
      for (double v : x.time_to_goal_s) g += v;
      s /= static_cast<double>(x.success_speed_mps.size());
      g /= static_cast<double>(x.time_to_goal_s.size());
      const auto [lo, hi] = bootstrap_mean_95(x.success_speed_mps, 12345);
      char b[96];
      std::snprintf(b, sizeof b, "%.2f [%.2f, %.2f]", s, lo, hi);
      speed = b;
      std::snprintf(b, sizeof b, "%.1f", g);
      ttg = b;
    }
    md << "| " << p << " | " << x.n << " | " << pct(x.goal, x.n) << " | " << pct(x.collision, x.n)
       << " (" << x.rock << ") | " << pct(x.tip_slide, x.n) << " | " << pct(x.other, x.n) << " | "
       << speed << " | " << ttg << " |\n";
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
  if (!figures) return;
  // Debian's interpreter, where python3-matplotlib installs (a pyenv shim
  // earlier on PATH would not see it).
  if (std::system("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") != 0) {
    std::fprintf(stderr,
                 "figures skipped: python3-matplotlib is not installed (apt-get install "
                 "python3-matplotlib)\n");
    return;
  }
  const std::string cmd =
      std::string("/usr/bin/python3 '") + RAMP_SIM_FIGURES_SCRIPT + "' '" + dir + "'";
  if (std::system(cmd.c_str()) != 0) std::fprintf(stderr, "figures failed: %s\n", cmd.c_str());
}

}  // namespace ramp::sim
