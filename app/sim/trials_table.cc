#include "app/sim/trials_table.hpp"

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "app/config/settings.hpp"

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

std::string describe(const TrialKey& k) { return k.pipeline + " seed " + std::to_string(k.seed); }

std::optional<TrialKey> trial_key(const std::vector<std::string>& cells) {
  if (cells.size() < 3 || cells[1].empty()) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const unsigned long long seed = std::strtoull(cells[2].c_str(), &end, 10);
  if (cells[2].empty() || *end != '\0' || errno == ERANGE) return std::nullopt;
  return TrialKey{cells[1], seed};
}

TrialsCsvAppender::TrialsCsvAppender(std::string path, std::string header, bool resume)
    : path_(std::move(path)), header_(std::move(header)) {
  std::ifstream in(path_);
  std::string line;
  if (resume && in && std::getline(in, line) && !in.eof()) {
    if (line != header_) {
      throw app::ConfigError({"--resume: '" + path_ +
                              "': its columns differ from this experiment's, allowed: the "
                              "trials.csv of the same experiment"});
    }
    const std::size_t width = csv_cells(header_).size();
    // getline leaves eof set on a last line without its line break: cut short.
    while (std::getline(in, line) && !in.eof()) {
      const auto cells = csv_cells(line);
      const auto key = trial_key(cells);
      if (key && cells.size() == width) rows_.emplace(*key, line);
    }
  }
  std::vector<const std::string*> kept;
  for (const auto& [key, row] : rows_) kept.push_back(&row);
  write_whole(kept);
  out_.open(path_, std::ios::app);
  if (!out_) throw std::runtime_error("cannot append to " + path_);
}

void TrialsCsvAppender::append(const TrialKey& key, const std::string& row) {
  std::lock_guard<std::mutex> lock(mutex_);
  out_ << row << "\n" << std::flush;
  if (!out_) throw std::runtime_error("cannot write " + path_);
  rows_.emplace(key, row);
}

void TrialsCsvAppender::rewrite_in_order(const std::vector<TrialKey>& order) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<const std::string*> rows;
  for (const auto& key : order) {
    const auto it = rows_.find(key);
    if (it == rows_.end()) throw std::runtime_error(path_ + ": no row of " + describe(key));
    rows.push_back(&it->second);
  }
  out_.close();
  write_whole(rows);
  out_.open(path_, std::ios::app);
}

// Written beside and renamed over: a kill leaves the old file or the new one.
void TrialsCsvAppender::write_whole(const std::vector<const std::string*>& rows) {
  const std::string tmp = path_ + ".tmp";
  {
    std::ofstream f(tmp, std::ios::trunc);
    f << header_ << "\n";
    for (const std::string* row : rows) f << *row << "\n";
    if (!f.flush()) throw std::runtime_error("cannot write " + tmp);
  }
  std::filesystem::rename(tmp, path_);
}

}  // namespace ramp::sim
