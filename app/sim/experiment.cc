#include "app/sim/experiment.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "app/sim/factors.hpp"
#include "app/sim/install_paths.hpp"
#include "app/sim/manifest.hpp"
#include "app/sim/pipeline.hpp"
#include "app/sim/summary.hpp"
#include "app/sim/trial_source.hpp"
#include "app/sim/trials_table.hpp"

namespace ramp::sim {
namespace {

namespace fs = std::filesystem;

// Robot settings a trial runs with, per robot config a family's variants
// name, and per pipeline: loaded once each.
class SettingsCache {
 public:
  SettingsCache(const Options& o, bool one_planner_thread)
      : o_(o), one_thread_(one_planner_thread) {}
  const app::Settings& get(const Scenario& s, const std::string& pipeline) {
    const std::string key = robot_config_path(o_, s) + "|" + pipeline;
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

// What this part runs: its trials in the experiment's order and each seed's
// scenario (every pipeline runs the same one).
struct Part {
  std::vector<TrialKey> trials;
  std::map<std::uint64_t, TrialSetup> setups;
};

Part plan_part(const Options& o, const TrialSource& source) {
  Part part;
  for (const auto& t : planned_trials(o.pipelines, o.trials, o.seed, o.shard_count)) {
    if (t.shard != o.shard_index) continue;
    part.trials.push_back(t.key);
    if (part.setups.count(t.key.seed) == 0) part.setups.emplace(t.key.seed, source.at(t.key.seed));
  }
  return part;
}

ManifestInputs manifest_inputs(const Options& o, const TrialSource& source, const Part& part) {
  ManifestInputs in{o.family.empty() ? "scenario" : "family",
                    o.family.empty() ? o.scenario : o.family,
                    source.name(),
                    {}};
  std::set<std::string> configs;
  for (const auto& [seed, setup] : part.setups)
    configs.insert(robot_config_path(o, setup.scenario));
  const fs::path root = fs::weakly_canonical(repo_root());
  for (const auto& path : configs) {
    // Named by its place in the repository, the same on every machine.
    const fs::path relative = fs::weakly_canonical(path).lexically_relative(root);
    const bool inside = !relative.empty() && *relative.begin() != "..";
    in.robot_configs.push_back(
        {inside ? relative.string() : fs::path(path).filename().string(), path});
  }
  return in;
}

// --resume: the directory's manifest, when there is one, must be this part's.
void check_resumable(const Options& o, const nlohmann::json& manifest) {
  if (!fs::exists(o.out + "/" + kManifestFile)) return;
  const nlohmann::json old = read_manifest(o.out);
  std::string d = experiment_difference(old, "the directory's", manifest, "this run's");
  if (d.empty() && old.at("shard").at("index") != manifest.at("shard").at("index"))
    d = "shard.index";
  if (d.empty() && old.at("shard").at("count") != manifest.at("shard").at("count"))
    d = "shard.count";
  if (!d.empty()) {
    throw app::ConfigError({"--resume: '" + o.out + "/" + kManifestFile +
                            "' is of another experiment or shard (" + d +
                            "), allowed: the same command line and build as the run resumed"});
  }
}

void write_inputs(const Options& o, const TrialSource& source, const Part& part) {
  fs::create_directories(o.out + "/traces");
  write_scenarios(o.out, part.setups);
  const std::vector<FamilyDimension> dims = source.dimensions();
  if (!dims.empty()) write_factor_spec(o.out + "/" + kFactorSpecFile, dims);
}

// Runs the trials not yet in `csv` on `threads` threads, each row appended
// as its trial ends.
void run_pending(const Options& o, const Part& part, const std::vector<std::string>& factor_names,
                 int threads, TrialsCsvAppender& csv) {
  std::vector<TrialKey> pending;
  for (const auto& key : part.trials) {
    if (csv.rows().count(key) == 0) pending.push_back(key);
  }
  if (pending.size() < part.trials.size()) {
    std::fprintf(stderr, "resume: %zu of %zu trials already in %s/trials.csv\n",
                 part.trials.size() - pending.size(), part.trials.size(), o.out.c_str());
  }
  SettingsCache settings(o, threads > 1);
  std::vector<const app::Settings*> job_settings;
  for (const auto& k : pending)
    job_settings.push_back(&settings.get(part.setups.at(k.seed).scenario, k.pipeline));
  std::atomic<std::size_t> next{0}, done{0}, successes{0};
  std::mutex print;
  const auto t0 = std::chrono::steady_clock::now();
  const auto worker = [&] {
    for (std::size_t i = next++; i < pending.size(); i = next++) {
      const TrialKey& k = pending[i];
      const TrialSetup& setup = part.setups.at(k.seed);
      const TrialResult r =
          run_trial(setup.scenario, *job_settings[i], k.seed, k.pipeline, repo_root());
      write_trace_csv(o.out + "/traces/" + k.pipeline + "_" + std::to_string(k.seed) + ".csv", r);
      csv.append(k, trials_csv_row(r, &setup, factor_names));
      successes += r.report.outcome == Outcome::kGoal;
      const std::size_t n = ++done;
      const double el =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::lock_guard<std::mutex> lock(print);
      std::fprintf(stderr, "[%zu/%zu] %zu reached the goal | %.0f s elapsed, ETA %.0f s | %s\n", n,
                   pending.size(), successes.load(), el,
                   el / static_cast<double>(n) * static_cast<double>(pending.size() - n),
                   trial_line(r).c_str());
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::fprintf(stderr, "%zu trials in %.1f s on %d threads\n", pending.size(), wall, threads);
}

}  // namespace

std::string repo_root() {
  // ramp-sim is run from the repository root or from build*/bin below it;
  // installed, anywhere (the package's /usr/share/ramp-sim has config/).
  for (fs::path p = fs::current_path(); !p.empty(); p = p.parent_path()) {
    if (fs::exists(p / "config/scenarios")) return p.string();
    if (p == p.parent_path()) break;
  }
  const std::string installed = installed_data_dir();
  return !installed.empty() && fs::exists(installed + "/config/scenarios") ? installed : ".";
}

std::string robot_config_path(const Options& o, const Scenario& s) {
  return !o.config.empty()               ? o.config
         : s.robot_config.front() == '/' ? s.robot_config
                                         : repo_root() + "/" + s.robot_config;
}

app::Settings load_robot(const Options& o, const Scenario& s) {
  return app::load_settings_file(robot_config_path(o, s));
}

int run_experiment(const Options& o) {
  const TrialSource source(o.scenario, o.family);
  const Part part = plan_part(o, source);
  if (o.shard_from != "" && o.shard_from != "--shard") {
    std::fprintf(stderr, "experiment: shard %d/%d from %s\n", o.shard_index, o.shard_count,
                 o.shard_from.c_str());
  }
  const nlohmann::json manifest = experiment_manifest(o, manifest_inputs(o, source, part));
  if (o.resume) check_resumable(o, manifest);
  write_manifest(o.out, manifest);
  write_inputs(o, source, part);
  std::vector<std::string> factor_names;
  for (const auto& d : source.dimensions()) factor_names.push_back(d.name);
  TrialsCsvAppender csv(o.out + "/trials.csv", trials_csv_header(factor_names), o.resume);
  const int threads =
      o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  run_pending(o, part, factor_names, threads, csv);
  csv.rewrite_in_order(part.trials);
  if (o.shard_count == 1) finish_outputs(o.out, source.name(), o.pipelines, o.figures);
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
