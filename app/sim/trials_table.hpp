// trials.csv read by its header, so the summary, the factor tables and the
// merge take files with or without the later columns (feasibility, a
// family's factors) alike.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace ramp::sim {

struct TrialsTable {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;

  // -1 when absent.
  [[nodiscard]] int column(const std::string& name) const noexcept;
  // "" when the column is absent or the row short.
  [[nodiscard]] const std::string& at(std::size_t row, int column) const noexcept;
  // A trial is feasible unless its feasible cell says 0 (no cell: a file
  // from before the column, or HIL).
  [[nodiscard]] bool feasible(std::size_t row) const noexcept;
};

// Cells of one line; a trailing separator gives a last empty cell.
std::vector<std::string> csv_cells(const std::string& line);
// Throws std::runtime_error when the file is missing.
TrialsTable read_trials_table(const std::string& path);

}  // namespace ramp::sim
