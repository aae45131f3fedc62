#include "cellmatrix/io/csv_grid.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>

#include "cellmatrix/core/error.hpp"
#include "cellmatrix/core/input_files.hpp"
#include "cellmatrix/io/csv_reader.hpp"

namespace cellmatrix {

CsvGrid read_csv_grid(const std::filesystem::path& path,
                      const std::function<std::string(double)>& check) {
  if (const std::string problem = input_file_problem(path); !problem.empty()) {
    throw InputError(path.string(), 0, "", "cannot read it: it " + problem);
  }
  std::ifstream in(path);
  if (!in)
    throw InputError(path.string(), 0, "", std::string("cannot open: ") + std::strerror(errno));
  std::vector<std::vector<double>> rows;
  std::string line;
  for (int line_number = 1; std::getline(in, line); ++line_number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::vector<double> row;
    // split_csv_line keeps a trailing empty field ("1,2," is three fields, the last not a
    // number), where splitting with getline dropped it and read the row as two values.
    for (const std::string& field : split_csv_line(line)) {
      char* end = nullptr;
      const double value = std::strtod(field.c_str(), &end);
      while (end && (*end == ' ' || *end == '\t')) ++end;
      if (field.empty() || end == field.c_str() || *end != '\0') {
        throw InputError(path.string(), line_number, "", "not a number: '" + excerpt(field) + "'");
      }
      if (check) {
        if (const std::string problem = check(value); !problem.empty()) {
          throw InputError(path.string(), line_number, "", problem + ": '" + excerpt(field) + "'");
        }
      }
      row.push_back(value);
    }
    if (!rows.empty() && row.size() != rows.front().size()) {
      throw InputError(path.string(), line_number, "",
                       "row has " + std::to_string(row.size()) + " values, the first row " +
                           std::to_string(rows.front().size()));
    }
    rows.push_back(std::move(row));
  }
  CsvGrid grid;
  grid.height = static_cast<int>(rows.size());
  grid.width = rows.empty() ? 0 : static_cast<int>(rows.front().size());
  for (auto it = rows.rbegin(); it != rows.rend(); ++it) {
    grid.values.insert(grid.values.end(), it->begin(), it->end());
  }
  return grid;
}

}  // namespace cellmatrix
