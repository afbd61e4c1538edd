#include "app/sim/factors.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "app/sim/stats.hpp"
#include "app/sim/trials_table.hpp"

namespace ramp::sim {
namespace {

constexpr const char* kColumnPrefix = "f_";
constexpr char kChoiceSeparator = '|';

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

bool parse_number(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(v);
}

// A dimension without a spec (trials.csv from elsewhere): numbers seen in
// more values than there are bins are a range, anything else a choice.
FamilyDimension infer(const std::string& name, const TrialsTable& t, int col) {
  FamilyDimension d;
  d.name = name;
  bool numeric = true;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const std::string& v = t.at(i, col);
    if (v.empty()) continue;
    if (std::find(d.choices.begin(), d.choices.end(), v) == d.choices.end()) d.choices.push_back(v);
    double x = 0.0;
    if (parse_number(v, x)) {
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    } else {
      numeric = false;
    }
  }
  d.numeric = numeric && d.choices.size() > static_cast<std::size_t>(kNumericBins);
  if (d.numeric) {
    d.min = lo;
    d.max = hi;
    d.choices.clear();
  }
  return d;
}

// The spec's options, then any value seen that it does not list.
void add_unlisted_options(FamilyDimension& d, const TrialsTable& t, int col) {
  if (d.numeric) return;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const std::string& v = t.at(i, col);
    if (!v.empty() && std::find(d.choices.begin(), d.choices.end(), v) == d.choices.end())
      d.choices.push_back(v);
  }
}

struct Counts {
  int n = 0, goal = 0, collision = 0, infeasible = 0;
};

std::string csv_quoted(const std::string& s) { return "\"" + s + "\""; }

}  // namespace

void write_factor_spec(const std::string& path, const std::vector<FamilyDimension>& dims) {
  std::ofstream f(path);
  f << "name,kind,min,max,choices\n";
  for (const auto& d : dims) {
    std::string choices;
    for (const auto& c : d.choices) choices += (choices.empty() ? "" : "|") + c;
    std::replace(choices.begin(), choices.end(), ',', ';');
    char b[64];
    std::snprintf(b, sizeof b, "%.17g,%.17g", d.min, d.max);
    f << d.name << "," << (d.numeric ? "range" : "choice") << "," << b << "," << choices << "\n";
  }
  if (!f) throw std::runtime_error("cannot write " + path);
}

std::vector<FamilyDimension> read_factor_spec(const std::string& path) {
  std::vector<FamilyDimension> out;
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line)) return out;
  while (std::getline(in, line)) {
    const auto c = csv_cells(line);
    if (c.size() < 5) continue;
    FamilyDimension d;
    d.name = c[0];
    d.numeric = c[1] == "range";
    d.min = std::strtod(c[2].c_str(), nullptr);
    d.max = std::strtod(c[3].c_str(), nullptr);
    std::stringstream choices(c[4]);
    for (std::string o; std::getline(choices, o, kChoiceSeparator);) d.choices.push_back(o);
    out.push_back(std::move(d));
  }
  return out;
}

std::vector<FactorBin> factor_bins(const FamilyDimension& d) {
  std::vector<FactorBin> bins;
  if (!d.numeric) {
    for (const auto& c : d.choices) bins.push_back({c, 0.0, 0.0});
    return bins;
  }
  if (!(d.max > d.min)) return {{fmt(d.min), d.min, d.max}};
  const double w = (d.max - d.min) / kNumericBins;
  for (int i = 0; i < kNumericBins; ++i) {
    const double lo = d.min + i * w, hi = i + 1 == kNumericBins ? d.max : d.min + (i + 1) * w;
    bins.push_back({"[" + fmt(lo) + ", " + fmt(hi) + (i + 1 == kNumericBins ? "]" : ")"), lo, hi});
  }
  return bins;
}

int factor_bin(const FamilyDimension& d, const std::vector<FactorBin>& bins,
               const std::string& value) {
  if (!d.numeric) {
    const auto it = std::find_if(bins.begin(), bins.end(),
                                 [&](const FactorBin& b) { return b.label == value; });
    return it == bins.end() ? -1 : static_cast<int>(it - bins.begin());
  }
  double v = 0.0;
  if (!parse_number(value, v) || bins.empty()) return -1;
  const double slack = 1e-9 * std::max(1.0, std::abs(d.max - d.min));
  if (v < d.min - slack || v > d.max + slack) return -1;
  if (bins.size() == 1) return 0;
  const double w = (d.max - d.min) / static_cast<double>(bins.size());
  const int i = static_cast<int>(std::floor((v - d.min) / w));
  return std::clamp(i, 0, static_cast<int>(bins.size()) - 1);
}

std::string write_factors(const std::string& dir, const std::string& title,
                          const std::vector<std::string>& pipelines) {
  const TrialsTable t = read_trials_table(dir + "/trials.csv");
  const std::vector<FamilyDimension> spec = read_factor_spec(dir + "/" + kFactorSpecFile);
  const int pipeline_col = t.column("pipeline"), outcome_col = t.column("outcome");
  std::ostringstream md, csv;
  md << "# " << title << ": results by factor\n\n"
     << "Per sampled dimension of the family: success and collision rates (Wilson 95%) per\n"
     << "pipeline in each bin (a range: " << kNumericBins
     << " equal-width bins over the family's range; a\n"
     << "choice: its options). Infeasible trials are not in the rates; the last column counts "
        "them.\n";
  csv << "factor,bin,bin_lo,bin_hi,pipeline,trials,goal,collision,infeasible,success_pct,"
         "success_lo_pct,success_hi_pct,collision_pct,collision_lo_pct,collision_hi_pct\n";
  int factors = 0;
  for (std::size_t col = 0; col < t.columns.size(); ++col) {
    const std::string& column = t.columns[col];
    if (column.rfind(kColumnPrefix, 0) != 0) continue;
    ++factors;
    const std::string name = column.substr(2);
    const auto known = std::find_if(spec.begin(), spec.end(),
                                    [&](const FamilyDimension& d) { return d.name == name; });
    FamilyDimension d = known != spec.end() ? *known : infer(name, t, static_cast<int>(col));
    add_unlisted_options(d, t, static_cast<int>(col));
    const std::vector<FactorBin> bins = factor_bins(d);
    std::vector<std::map<std::string, Counts>> counts(bins.size());
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
      const int b = factor_bin(d, bins, t.at(i, static_cast<int>(col)));
      if (b < 0) continue;
      Counts& c = counts[static_cast<std::size_t>(b)][t.at(i, pipeline_col)];
      if (!t.feasible(i)) {
        ++c.infeasible;
        continue;
      }
      ++c.n;
      c.goal += t.at(i, outcome_col) == "goal";
      c.collision += t.at(i, outcome_col) == "collision";
    }
    md << "\n## " << name << "\n\n"
       << "| bin | pipeline | trials | success | collision | infeasible |\n"
       << "|---|---|---|---|---|---|\n";
    for (std::size_t b = 0; b < bins.size(); ++b) {
      for (const auto& p : pipelines) {
        const Counts c = counts[b].count(p) ? counts[b].at(p) : Counts{};
        md << "| " << bins[b].label << " | " << p << " | " << c.n << " | "
           << percent_wilson_95(c.goal, c.n) << " | " << percent_wilson_95(c.collision, c.n)
           << " | " << c.infeasible << " |\n";
        const auto [slo, shi] = wilson_95(c.goal, c.n);
        const auto [clo, chi] = wilson_95(c.collision, c.n);
        const auto rate = [&](int k) { return c.n ? fmt(100.0 * k / c.n) : std::string(); };
        csv << name << "," << csv_quoted(bins[b].label) << "," << fmt(bins[b].lo) << ","
            << fmt(bins[b].hi) << "," << p << "," << c.n << "," << c.goal << "," << c.collision
            << "," << c.infeasible << "," << rate(c.goal) << "," << fmt(100 * slo) << ","
            << fmt(100 * shi) << "," << rate(c.collision) << "," << fmt(100 * clo) << ","
            << fmt(100 * chi) << "\n";
      }
    }
  }
  if (factors == 0) return "";
  std::ofstream(dir + "/factors.md") << md.str();
  std::ofstream(dir + "/factors.csv") << csv.str();
  return md.str();
}

}  // namespace ramp::sim
