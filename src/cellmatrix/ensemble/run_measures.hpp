// The final measures of one run of a sweep: one summary.csv column per measure, one CSV field
// per run (empty where a measure does not apply, e.g. the copy counts of a run without a CPM
// sweep).
//
// A measure reads the run folder's outputs, so adding one (e.g. from the morphometry library)
// is one entry in run_measures(). Only deterministic values are measures: wall times and
// rates (wall_time_s, copy_attempts_per_s, time_per_phase) stay in summary.json and runs.csv,
// so that summary.csv is byte-identical whatever the thread or rank count.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cellmatrix {

// The rows of the last sampled MCS of a cells.csv table.
struct LastCellSample {
  std::optional<std::int64_t> mcs;  // none: no cells.csv, or no rows
  // Every column of those rows, in file order; text fields (the kind) are NaN.
  std::map<std::string, std::vector<double>, std::less<>> columns;

  // The mean of a column over the cells of the sample; none without rows or column.
  std::optional<double> mean(std::string_view column) const;
};

// Parses cells.csv text (header line, then rows grouped by MCS in increasing order). Throws
// std::runtime_error for a table without an `mcs` column.
LastCellSample last_cell_sample(std::string_view cells_csv);

struct RunOutputs {
  nlohmann::json summary;     // summary.json
  LastCellSample last_cells;  // from cells.csv (empty if the run has none)
};

// Reads summary.json and cells.csv of a finished run folder. Throws std::runtime_error if
// summary.json is missing or malformed.
RunOutputs read_run_outputs(const std::filesystem::path& run_folder);

struct Measure {
  std::string column;
  std::function<std::string(const RunOutputs&)> field;  // the CSV field ("" if none)
};

// Every measure, in summary.csv column order.
const std::vector<Measure>& run_measures();
std::vector<std::string> measure_columns();
std::vector<std::string> measure_fields(const RunOutputs& outputs);

}  // namespace cellmatrix
