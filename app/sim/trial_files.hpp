// A trial's written forms: the line printed, its trials.csv row and its
// trace.csv.
#pragma once

#include <string>
#include <vector>

#include "app/sim/sil.hpp"
#include "app/sim/trial_source.hpp"

namespace ramp::sim {

std::string trial_line(const TrialResult& r);
// trials.csv's first line, without the line break; factor_names: a family's
// dimensions (a column each).
std::string trials_csv_header(const std::vector<std::string>& factor_names = {});
// One trial's row, without the line break. setup: its feasibility and a
// family's factors, or nullptr (HIL: those cells left empty).
std::string trials_csv_row(const TrialResult& r, const TrialSetup* setup,
                           const std::vector<std::string>& factor_names = {});
// setups: one a row, or empty.
void write_trials_csv(const std::string& path, const std::vector<TrialResult>& rows,
                      const std::vector<const TrialSetup*>& setups = {},
                      const std::vector<std::string>& factor_names = {});
void write_trace_csv(const std::string& path, const TrialResult& r);

}  // namespace ramp::sim
