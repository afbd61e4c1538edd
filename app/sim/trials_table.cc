#include "app/sim/trials_table.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace ramp::sim {

int TrialsTable::column(const std::string& name) const noexcept {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return static_cast<int>(i);
  }
  return -1;
}

const std::string& TrialsTable::at(std::size_t row, int column) const noexcept {
  static const std::string kEmpty;
  if (column < 0 || row >= rows.size()) return kEmpty;
  const auto& r = rows[row];
  return static_cast<std::size_t>(column) < r.size() ? r[static_cast<std::size_t>(column)] : kEmpty;
}

bool TrialsTable::feasible(std::size_t row) const noexcept {
  return at(row, column("feasible")) != "0";
}

std::vector<std::string> csv_cells(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::stringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

TrialsTable read_trials_table(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("no " + path);
  TrialsTable t;
  std::string line;
  std::getline(in, line);
  t.columns = csv_cells(line);
  while (std::getline(in, line)) {
    if (!line.empty()) t.rows.push_back(csv_cells(line));
  }
  return t;
}

}  // namespace ramp::sim
