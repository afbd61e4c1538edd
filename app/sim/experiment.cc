#include "app/sim/experiment.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "app/sim/pipeline.hpp"
#include "app/sim/summary.hpp"

namespace ramp::sim {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, sep);) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

template <class T>
T number(const std::string& flag, const std::string& v, T lo, T hi) {
  std::istringstream in(v);
  T x{};
  if (!(in >> x) || !in.eof() || x < lo || x > hi) {
    throw app::ConfigError({flag + ": found '" + v + "', allowed: a number in [" +
                            std::to_string(lo) + ", " + std::to_string(hi) + "]"});
  }
  return x;
}

const char* outcome_name(Outcome o) {
  return kOutcomeNames[static_cast<std::size_t>(o)].first.data();
}

std::string num(double v, int digits = 3) {
  if (!std::isfinite(v)) return "";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

}  // namespace

Options parse_options(const std::vector<std::string>& args) {
  Options o;
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    const auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw app::ConfigError({a + ": needs a value"});
      return args[++i];
    };
    if (a == "--scenario") {
      o.scenario = value();
    } else if (a == "--config") {
      o.config = value();
    } else if (a == "--out") {
      o.out = value();
    } else if (a == "--pipeline" || a == "--pipelines") {
      o.pipelines = split(value(), ',');
    } else if (a == "--trials") {
      o.trials = number<int>(a, value(), 1, 100000);
    } else if (a == "--seed") {
      o.seed = number<std::uint64_t>(a, value(), 0, ~std::uint64_t{0} / 2);
    } else if (a == "--jobs") {
      o.jobs = number<int>(a, value(), 0, 256);
    } else if (a == "--alpha-scale") {
      o.alpha_scale = number<double>(a, value(), 1e-6, 1e9);
    } else if (a == "--no-figures") {
      o.figures = false;
    } else if (a == "--shard") {
      const auto parts = split(value(), '/');
      if (parts.size() != 2)
        throw app::ConfigError({"--shard: found '" + args[i] + "', allowed: I/N"});
      o.shard_count = number<int>(a, parts[1], 1, 100000);
      o.shard_index = number<int>(a, parts[0], 0, o.shard_count - 1);
    } else if (args[0] == "merge" && a.rfind("--", 0) != 0) {
      o.parts.push_back(a);
    } else {
      throw app::ConfigError({"unknown option '" + a + "'"});
    }
  }
  if (args[0] != "merge" && o.scenario.empty())
    throw app::ConfigError({"--scenario FILE is required"});
  if ((args[0] == "experiment" || args[0] == "merge") && o.out.empty()) {
    throw app::ConfigError({"--out DIR is required"});
  }
  if (args[0] == "experiment" && o.pipelines.empty()) {
    throw app::ConfigError({"--pipelines is required, e.g. p1,p2,p3,ramp25,ramp60,ramp75"});
  }
  return o;
}

std::string repo_root() {
  // ramp-sim is run from the repository root or from build*/bin below it.
  for (fs::path p = fs::current_path(); !p.empty(); p = p.parent_path()) {
    if (fs::exists(p / "config/scenarios")) return p.string();
    if (p == p.parent_path()) break;
  }
  return ".";
}

app::Settings load_robot(const Options& o, const Scenario& s) {
  const std::string path = !o.config.empty()               ? o.config
                           : s.robot_config.front() == '/' ? s.robot_config
                                                           : repo_root() + "/" + s.robot_config;
  return app::load_settings_file(path);
}

std::string trial_line(const TrialResult& r) {
  const auto& o = r.report;
  const double sim_s = r.trace.empty() ? 0.0 : r.trace.back().t_s;
  std::ostringstream s;
  s << r.scenario << " " << r.pipeline << " seed " << r.seed << ": " << outcome_name(o.outcome)
    << " at " << num(o.t_s, 2) << " s";
  if (o.outcome == Outcome::kCollision) s << " (" << num(o.impact_speed_mps, 2) << " m/s)";
  s << ", avg " << num(r.avg_speed_mps, 2) << " m/s, max " << num(r.max_speed_mps, 2)
    << " m/s, closest rock " << num(o.min_rock_clearance_m, 2) << " m; " << num(sim_s, 1)
    << " s simulated in " << num(r.wall_s, 1) << " s wall (" << num(sim_s / r.wall_s, 2)
    << "x real time)";
  return s.str();
}

void write_trials_csv(const std::string& path, const std::vector<TrialResult>& rows) {
  std::ofstream f(path);
  f << kTrialsHeader << "\n";
  for (const auto& r : rows) {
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
      << num(sim_s, 2) << "," << num(r.wall_s, 2) << "\n";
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

int run_experiment(const Options& o) {
  const Scenario s = load_scenario_file(o.scenario);
  const app::Settings robot = load_robot(o, s);
  const double scale = o.alpha_scale > 0 ? o.alpha_scale : default_alpha_scale(robot);
  struct Job {
    std::string pipeline;
    std::uint64_t seed;
  };
  std::vector<Job> jobs;
  std::vector<app::Settings> per_pipeline;
  for (std::size_t p = 0; p < o.pipelines.size(); ++p) {
    per_pipeline.push_back(pipeline_settings(robot, o.pipelines[p], scale));
    for (int k = 0; k < o.trials; ++k) {
      const std::size_t g = p * static_cast<std::size_t>(o.trials) + static_cast<std::size_t>(k);
      if (g % static_cast<std::size_t>(o.shard_count) != static_cast<std::size_t>(o.shard_index))
        continue;
      jobs.push_back({o.pipelines[p], o.seed + static_cast<std::uint64_t>(k)});
    }
  }
  const int threads =
      o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  // Trials side by side: each planner gets one thread, so J trials use J cores.
  if (threads > 1) {
    for (auto& ps : per_pipeline) ps.planner.threads = 1;
  }
  fs::create_directories(o.out + "/traces");
  std::vector<TrialResult> results(jobs.size());
  std::atomic<std::size_t> next{0}, done{0}, successes{0};
  std::mutex print;
  const auto t0 = std::chrono::steady_clock::now();
  const auto worker = [&] {
    for (std::size_t i = next++; i < jobs.size(); i = next++) {
      const auto p = static_cast<std::size_t>(
          std::find(o.pipelines.begin(), o.pipelines.end(), jobs[i].pipeline) -
          o.pipelines.begin());
      results[i] = run_trial(s, per_pipeline[p], jobs[i].seed, jobs[i].pipeline, repo_root());
      write_trace_csv(
          o.out + "/traces/" + jobs[i].pipeline + "_" + std::to_string(jobs[i].seed) + ".csv",
          results[i]);
      successes += results[i].report.outcome == Outcome::kGoal;
      const std::size_t n = ++done;
      const double el =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::lock_guard<std::mutex> lock(print);
      std::fprintf(stderr, "[%zu/%zu] %zu reached the goal | %.0f s elapsed, ETA %.0f s | %s\n", n,
                   jobs.size(), successes.load(), el,
                   el / static_cast<double>(n) * static_cast<double>(jobs.size() - n),
                   trial_line(results[i]).c_str());
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  write_trials_csv(o.out + "/trials.csv", results);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::fprintf(stderr, "%zu trials in %.1f s on %d threads\n", jobs.size(), wall, threads);
  if (o.shard_count == 1) finish_outputs(o.out, s.name, o.pipelines, o.figures);
  return 0;
}

int merge_parts(const Options& o) {
  if (o.parts.empty()) throw app::ConfigError({"merge: name the part directories"});
  fs::create_directories(o.out + "/traces");
  std::ofstream all(o.out + "/trials.csv");
  all << kTrialsHeader << "\n";
  std::vector<std::string> pipelines;
  std::string scenario;
  for (const auto& part : o.parts) {
    std::ifstream in(part + "/trials.csv");
    if (!in) throw app::ConfigError({"merge: no trials.csv in '" + part + "'"});
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      if (line.empty()) continue;
      all << line << "\n";
      const auto cells = split(line, ',');
      scenario = cells[0];
      if (std::find(pipelines.begin(), pipelines.end(), cells[1]) == pipelines.end()) {
        pipelines.push_back(cells[1]);
      }
    }
    if (fs::exists(part + "/traces")) {
      fs::copy(part + "/traces", o.out + "/traces",
               fs::copy_options::recursive | fs::copy_options::overwrite_existing);
    }
  }
  all.close();
  finish_outputs(o.out, scenario, pipelines, o.figures);
  return 0;
}

}  // namespace ramp::sim
