// ramp-sim merge: the parts (--shard) of one experiment joined into one
// trials.csv in the experiment's order, then its summary and figures. Every
// part's manifest must describe the same experiment, and every trial of it
// must be in exactly one part.
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "app/sim/experiment.hpp"
#include "app/sim/factors.hpp"
#include "app/sim/manifest.hpp"
#include "app/sim/summary.hpp"
#include "app/sim/trials_table.hpp"

namespace ramp::sim {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void refuse(const std::string& what) { throw app::ConfigError({"merge: " + what}); }

// The parts' manifests, checked against the first: the same experiment in
// shards of the same count.
std::vector<nlohmann::json> read_manifests(const std::vector<std::string>& parts) {
  std::vector<nlohmann::json> out;
  for (const auto& part : parts) {
    out.push_back(read_manifest(part));
    const std::string d =
        experiment_difference(out.front(), "'" + parts.front() + "'", out.back(), "'" + part + "'");
    if (!d.empty()) refuse("the parts are of different experiments: " + d);
    if (out.back().at("shard").at("count") != out.front().at("shard").at("count")) {
      refuse("'" + part + "' is a shard of " + out.back().at("shard").at("count").dump() + ", '" +
             parts.front() + "' of " + out.front().at("shard").at("count").dump() +
             ", allowed: the shards of one split");
    }
  }
  return out;
}

struct Row {
  std::string text, part;
};

// Every part's rows by trial; a trial in two parts, or one the experiment
// does not have, is refused.
std::map<TrialKey, Row> read_rows(const std::vector<std::string>& parts,
                                  const std::set<TrialKey>& planned, std::string& header) {
  std::map<TrialKey, Row> rows;
  for (const auto& part : parts) {
    std::ifstream in(part + "/trials.csv");
    if (!in) refuse("no trials.csv in '" + part + "'");
    std::string line;
    std::getline(in, line);
    // The parts of one experiment have the same columns (a family's factors too).
    if (header.empty()) header = line;
    if (line != header) {
      refuse("'" + part +
             "/trials.csv': its columns differ from the first part's, allowed: parts "
             "of one experiment");
    }
    for (int number = 2; std::getline(in, line); ++number) {
      if (line.empty()) continue;
      const auto key = trial_key(csv_cells(line));
      const std::string where = "'" + part + "/trials.csv' line " + std::to_string(number);
      if (!key || planned.count(*key) == 0) {
        refuse(where + ": a trial its manifest's experiment does not have");
      }
      const auto [it, added] = rows.emplace(*key, Row{line, part});
      if (!added) {
        refuse("trial " + describe(*key) + " is in '" + it->second.part + "' and in " + where +
               ", allowed: each trial once (each shard's part once)");
      }
    }
  }
  return rows;
}

// The trials no part has, refused with their shards.
void check_complete(const std::vector<PlannedTrial>& plan, const std::map<TrialKey, Row>& rows,
                    int shard_count) {
  std::string missing;
  std::size_t n = 0;
  for (const auto& t : plan) {
    if (rows.count(t.key) != 0) continue;
    if (++n <= 10) {
      missing += (n == 1 ? "" : ", ") + describe(t.key) + " (shard " + std::to_string(t.shard) +
                 "/" + std::to_string(shard_count) + ")";
    }
  }
  if (n == 0) return;
  refuse(std::to_string(n) + " of " + std::to_string(plan.size()) + " trials missing: " + missing +
         (n > 10 ? ", ..." : "") +
         "; allowed: every shard's part, each complete (rerun a shard with --resume)");
}

void copy_trial_files(const std::string& part, const std::string& out) {
  for (const char* sub : {"traces", "scenarios"}) {
    if (!fs::exists(part + "/" + sub)) continue;
    fs::create_directories(out + "/" + sub);
    fs::copy(part + "/" + sub, out + "/" + sub,
             fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  }
  if (fs::exists(part + "/" + kFactorSpecFile)) {
    fs::copy_file(part + "/" + kFactorSpecFile, out + "/" + kFactorSpecFile,
                  fs::copy_options::overwrite_existing);
  }
}

}  // namespace

int merge_parts(const Options& o) {
  const std::vector<nlohmann::json> manifests = read_manifests(o.parts);
  const std::vector<PlannedTrial> plan = planned_trials(manifests.front());
  std::set<TrialKey> planned;
  for (const auto& t : plan) planned.insert(t.key);
  std::string header;
  const std::map<TrialKey, Row> rows = read_rows(o.parts, planned, header);
  const int shard_count = manifests.front().at("shard").at("count").get<int>();
  check_complete(plan, rows, shard_count);

  fs::create_directories(o.out + "/traces");
  {
    std::ofstream all(o.out + "/trials.csv");
    all << header << "\n";
    for (const auto& t : plan) all << rows.at(t.key).text << "\n";
    if (!all) throw std::runtime_error("cannot write " + o.out + "/trials.csv");
  }
  nlohmann::json merged = manifests.front();
  merged["shard"] = {{"index", 0}, {"count", 1}, {"from", "merge"}};
  merged["files"] = {{"parts", o.parts}};
  write_manifest(o.out, merged);
  for (const auto& part : o.parts) copy_trial_files(part, o.out);
  const nlohmann::json& e = merged.at("experiment");
  finish_outputs(o.out, e.at("source").at("name").get<std::string>(),
                 e.at("pipelines").get<std::vector<std::string>>(), o.figures);
  return 0;
}

}  // namespace ramp::sim
