// Results by factor: for each sampled dimension of a family (trials.csv's
// f_<name> columns), its bins (a numeric range: 4 equal-width bins over the
// family's range; a choice: one bin an option) and per pipeline the success
// and collision rates with Wilson 95% intervals. Infeasible trials
// (feasibility.hpp) are left out of the rates and counted apart. Read from
// trials.csv, so a merge of shards gives the same tables.
#pragma once

#include <string>
#include <vector>

#include "app/sim/family.hpp"

namespace ramp::sim {

// The family's dimensions beside trials.csv (their ranges and options).
inline constexpr const char* kFactorSpecFile = "factors_spec.csv";
void write_factor_spec(const std::string& path, const std::vector<FamilyDimension>& dims);
// Absent file: empty.
std::vector<FamilyDimension> read_factor_spec(const std::string& path);

struct FactorBin {
  std::string label;          // "[10, 16.2)", or the option's name
  double lo = 0.0, hi = 0.0;  // numeric
};
inline constexpr int kNumericBins = 4;
std::vector<FactorBin> factor_bins(const FamilyDimension& d);
// The bin of a trial's value, -1 for none (empty, or outside the range).
int factor_bin(const FamilyDimension& d, const std::vector<FactorBin>& bins,
               const std::string& value);

// Writes dir/factors.md and dir/factors.csv (figures.py draws one figure a
// factor from it) and returns the markdown; writes nothing and returns ""
// when trials.csv has no factor column. A dimension missing from
// factors_spec.csv is binned from the values seen.
std::string write_factors(const std::string& dir, const std::string& title,
                          const std::vector<std::string>& pipelines);

}  // namespace ramp::sim
