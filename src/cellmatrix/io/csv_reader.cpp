#include "cellmatrix/io/csv_reader.hpp"

#include <algorithm>
#include <fstream>

#include "cellmatrix/core/error.hpp"

namespace cellmatrix {

std::vector<std::string> split_csv_line(std::string_view line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c != '"') {
        fields.back() += c;
      } else if (i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else {
        quoted = false;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

std::optional<std::size_t> CsvTable::column(std::string_view name) const {
  const auto it = std::find(header.begin(), header.end(), name);
  if (it == header.end()) return std::nullopt;
  return static_cast<std::size_t>(it - header.begin());
}

std::optional<CsvTable> read_csv_table(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  CsvTable table;
  std::string line;
  if (std::getline(in, line)) table.header = split_csv_line(line);
  for (int line_number = 2; std::getline(in, line); ++line_number) {
    if (line.empty()) continue;
    table.rows.push_back(split_csv_line(line));
    if (table.rows.back().size() != table.header.size()) {
      throw InputError(path.string(), line_number, "",
                       "row has " + std::to_string(table.rows.back().size()) +
                           " fields, the header " + std::to_string(table.header.size()));
    }
  }
  return table;
}

}  // namespace cellmatrix
