// Reading back the CSV tables the run folder holds (cells.csv, metrics.csv, …), as CsvWriter
// writes them: one header line, comma-separated fields, RFC 4180 quoting ("a,b" and "" for a
// quote inside a quoted field), "\n" line ends. The one CSV reader of the library: `analyze`,
// the sweep's run measures and the Python bindings read tables through it.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cellmatrix {

// The fields of one line, unquoted; an empty line is one empty field.
std::vector<std::string> split_csv_line(std::string_view line);

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;  // each as wide as the header

  std::optional<std::size_t> column(std::string_view name) const;
};

// The table in `path`; nullopt when the file cannot be opened. Empty lines are skipped; a row
// of another width than the header is an InputError naming the file and the line.
std::optional<CsvTable> read_csv_table(const std::filesystem::path& path);

}  // namespace cellmatrix
