// trials.csv read by its header, so the summary, the factor tables and the
// merge take files with or without the later columns (feasibility, a
// family's factors) alike; and an experiment's trials.csv written a row at a
// time as its trials end.
#pragma once

#include <compare>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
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

// One trial of an experiment: its pipeline and seed (a row's second and
// third cells).
struct TrialKey {
  std::string pipeline;
  std::uint64_t seed = 0;
  auto operator<=>(const TrialKey&) const = default;
};
std::string describe(const TrialKey& k);  // "ramp60 seed 7"
// nullopt when the cells hold no pipeline and seed.
std::optional<TrialKey> trial_key(const std::vector<std::string>& cells);

// An experiment's trials.csv, each row appended and flushed as its trial
// ends: a killed or pre-empted run keeps the trials it finished.
class TrialsCsvAppender {
 public:
  // resume false: a new file of the header. resume true: the file's complete
  // rows are kept (a last line without its line break, cut by the kill, is
  // dropped, as is a row of the wrong width); a file of other columns is
  // refused (app::ConfigError). A missing file is a new one either way.
  TrialsCsvAppender(std::string path, std::string header, bool resume);
  // The rows kept from the file, by trial.
  [[nodiscard]] const std::map<TrialKey, std::string>& rows() const noexcept { return rows_; }
  // Thread-safe; throws std::runtime_error when the write fails.
  void append(const TrialKey& key, const std::string& row);
  // The file again with the rows in `order` (the experiment's own), so a
  // resumed run leaves the file an uninterrupted one does. Throws
  // std::runtime_error when a trial of `order` has no row.
  void rewrite_in_order(const std::vector<TrialKey>& order);

 private:
  void write_whole(const std::vector<const std::string*>& rows);
  std::string path_, header_;
  std::ofstream out_;
  std::mutex mutex_;
  std::map<TrialKey, std::string> rows_;
};

}  // namespace ramp::sim
