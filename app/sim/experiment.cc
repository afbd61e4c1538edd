#include "app/sim/experiment.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "app/sim/factors.hpp"
#include "app/sim/pipeline.hpp"
#include "app/sim/summary.hpp"
#include "app/sim/trial_source.hpp"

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

// A trials.csv cell from free text: no separator, no line break.
std::string cell(std::string s) {
  for (char& c : s) {
    if (c == ',' || c == '\n' || c == '\r') c = ';';
  }
  return s;
}

// Which scenario a command runs, named once: --scenario or --family.
void check_source(const std::string& command, const Options& o) {
  if (command == "merge") return;
  if (command == "sample-family") {
    if (o.family.empty()) throw app::ConfigError({"sample-family: name the family file"});
    return;
  }
  if (!o.scenario.empty() && !o.family.empty()) {
    throw app::ConfigError({"--scenario and --family: give one of them"});
  }
  if (command == "hil" && !o.family.empty()) {
    throw app::ConfigError(
        {"hil: --family: allowed: --scenario FILE (write a family's sample "
         "with `ramp-sim sample-family F --seed N --out FILE`)"});
  }
  if (o.scenario.empty() && o.family.empty()) {
    throw app::ConfigError({"--scenario FILE or --family FILE is required"});
  }
  if (!o.write_scenario.empty() && (command != "run" || o.family.empty())) {
    throw app::ConfigError({"--write-scenario: allowed only with run --family"});
  }
}

// Robot settings a trial runs with, per robot config a family's variants
// name, and per pipeline: loaded once each.
class SettingsCache {
 public:
  SettingsCache(const Options& o, bool one_planner_thread)
      : o_(o), one_thread_(one_planner_thread) {}
  const app::Settings& get(const Scenario& s, const std::string& pipeline) {
    const std::string key = (o_.config.empty() ? s.robot_config : o_.config) + "|" + pipeline;
    auto it = cache_.find(key);
    if (it != cache_.end()) return it->second;
    const app::Settings robot = load_robot(o_, s);
    const double scale = o_.alpha_scale > 0 ? o_.alpha_scale : default_alpha_scale(robot);
    app::Settings p = pipeline_settings(robot, pipeline, scale);
    // Trials side by side: each planner gets one thread, so J trials use J cores.
    if (one_thread_) p.planner.threads = 1;
    return cache_.emplace(key, std::move(p)).first->second;
  }

 private:
  const Options& o_;
  bool one_thread_;
  std::map<std::string, app::Settings> cache_;
};

// A family's trials as plain scenario files, so any one can be rerun.
void write_scenarios(const std::string& dir, const std::map<std::uint64_t, TrialSetup>& setups) {
  for (const auto& [seed, t] : setups) {
    if (t.yaml.empty()) continue;
    fs::create_directories(dir + "/scenarios");
    std::ofstream(dir + "/scenarios/seed_" + std::to_string(seed) + ".yaml")
        << scenario_file_text(t);
  }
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
    } else if (a == "--family") {
      o.family = value();
    } else if (a == "--write-scenario") {
      o.write_scenario = value();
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
    } else if (args[0] == "sample-family" && a.rfind("--", 0) != 0 && o.family.empty()) {
      o.family = a;
    } else {
      throw app::ConfigError({"unknown option '" + a + "'"});
    }
  }
  check_source(args[0], o);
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
  if (o.outcome == Outcome::kStuck || o.outcome == Outcome::kTimeout) {
    s << " [" << r.stand_reason << "]";
  }
  s << ", avg " << num(r.avg_speed_mps, 2) << " m/s, max " << num(r.max_speed_mps, 2)
    << " m/s, closest rock " << num(o.min_rock_clearance_m, 2) << " m; " << num(sim_s, 1)
    << " s simulated in " << num(r.wall_s, 1) << " s wall (" << num(sim_s / r.wall_s, 2)
    << "x real time)";
  return s.str();
}

void write_trials_csv(const std::string& path, const std::vector<TrialResult>& rows,
                      const std::vector<const TrialSetup*>& setups,
                      const std::vector<std::string>& factor_names) {
  std::ofstream f(path);
  f << kTrialsHeader << "," << kTrialsFeasibilityHeader;
  for (const auto& name : factor_names) f << "," << factor_column(name);
  f << "\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const TrialResult& r = rows[i];
    const TrialSetup* setup = i < setups.size() ? setups[i] : nullptr;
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
    f << "\n";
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
  const TrialSource source(o.scenario, o.family);
  struct Job {
    std::string pipeline;
    std::uint64_t seed;
  };
  std::vector<Job> jobs;
  std::map<std::uint64_t, TrialSetup> setups;  // by seed: every pipeline runs the same scenario
  for (std::size_t p = 0; p < o.pipelines.size(); ++p) {
    for (int k = 0; k < o.trials; ++k) {
      const std::size_t g = p * static_cast<std::size_t>(o.trials) + static_cast<std::size_t>(k);
      if (g % static_cast<std::size_t>(o.shard_count) != static_cast<std::size_t>(o.shard_index))
        continue;
      const std::uint64_t seed = o.seed + static_cast<std::uint64_t>(k);
      jobs.push_back({o.pipelines[p], seed});
      if (setups.count(seed) == 0) setups.emplace(seed, source.at(seed));
    }
  }
  const int threads =
      o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  SettingsCache settings(o, threads > 1);
  std::vector<const app::Settings*> job_settings;
  for (const auto& j : jobs)
    job_settings.push_back(&settings.get(setups.at(j.seed).scenario, j.pipeline));
  fs::create_directories(o.out + "/traces");
  write_scenarios(o.out, setups);
  const std::vector<FamilyDimension> dims = source.dimensions();
  if (!dims.empty()) write_factor_spec(o.out + "/" + kFactorSpecFile, dims);
  std::vector<TrialResult> results(jobs.size());
  std::atomic<std::size_t> next{0}, done{0}, successes{0};
  std::mutex print;
  const auto t0 = std::chrono::steady_clock::now();
  const auto worker = [&] {
    for (std::size_t i = next++; i < jobs.size(); i = next++) {
      results[i] = run_trial(setups.at(jobs[i].seed).scenario, *job_settings[i], jobs[i].seed,
                             jobs[i].pipeline, repo_root());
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
  std::vector<const TrialSetup*> row_setups;
  for (const auto& j : jobs) row_setups.push_back(&setups.at(j.seed));
  std::vector<std::string> factor_names;
  for (const auto& d : dims) factor_names.push_back(d.name);
  write_trials_csv(o.out + "/trials.csv", results, row_setups, factor_names);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::fprintf(stderr, "%zu trials in %.1f s on %d threads\n", jobs.size(), wall, threads);
  if (o.shard_count == 1) finish_outputs(o.out, source.name(), o.pipelines, o.figures);
  return 0;
}

int merge_parts(const Options& o) {
  if (o.parts.empty()) throw app::ConfigError({"merge: name the part directories"});
  fs::create_directories(o.out + "/traces");
  std::ofstream all(o.out + "/trials.csv");
  std::vector<std::string> pipelines;
  std::string scenario, header;
  for (const auto& part : o.parts) {
    std::ifstream in(part + "/trials.csv");
    if (!in) throw app::ConfigError({"merge: no trials.csv in '" + part + "'"});
    std::string line;
    std::getline(in, line);
    // The parts of one experiment have the same columns (a family's factors too).
    if (header.empty()) {
      header = line;
      all << header << "\n";
    } else if (line != header) {
      throw app::ConfigError({"merge: '" + part +
                              "/trials.csv': its columns differ from the "
                              "first part's, allowed: parts of one experiment"});
    }
    while (std::getline(in, line)) {
      if (line.empty()) continue;
      all << line << "\n";
      const auto cells = split(line, ',');
      scenario = cells[0].substr(0, cells[0].find('#'));  // a family's trial: "<family>#<seed>"
      if (std::find(pipelines.begin(), pipelines.end(), cells[1]) == pipelines.end()) {
        pipelines.push_back(cells[1]);
      }
    }
    for (const char* sub : {"traces", "scenarios"}) {
      if (!fs::exists(part + "/" + sub)) continue;
      fs::create_directories(o.out + "/" + sub);
      fs::copy(part + "/" + sub, o.out + "/" + sub,
               fs::copy_options::recursive | fs::copy_options::overwrite_existing);
    }
    if (fs::exists(part + "/" + kFactorSpecFile)) {
      fs::copy_file(part + "/" + kFactorSpecFile, o.out + "/" + kFactorSpecFile,
                    fs::copy_options::overwrite_existing);
    }
  }
  all.close();
  finish_outputs(o.out, scenario, pipelines, o.figures);
  return 0;
}

int sample_family_command(const Options& o) {
  const TrialSetup t = TrialSource("", o.family).at(o.seed);
  const std::string text = scenario_file_text(t);
  if (o.out.empty()) {
    std::fputs(text.c_str(), stdout);
    return 0;
  }
  std::ofstream f(o.out);
  f << text;
  if (!f) throw std::runtime_error("cannot write " + o.out);
  std::printf("%s: %s (%s)\n", o.out.c_str(), t.scenario.name.c_str(),
              t.feasibility.feasible ? "feasible" : "infeasible");
  return 0;
}

}  // namespace ramp::sim
