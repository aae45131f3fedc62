// Reading a lattice-shaped grid of numbers from a CSV file: one lattice row per line, the
// first line the TOP row (as an image is read), values separated by commas; empty lines are
// skipped. Used for initial cell layouts and Young's-modulus maps.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace cellmatrix {

struct CsvGrid {
  int width = 0;
  int height = 0;
  std::vector<double> values;  // lattice order: x + y·width, y = 0 the bottom row
};

// `check` (optional) validates each value and returns an error text ("" = fine). Throws
// InputError(file, line, "", message) for unreadable files, non-numbers, ragged rows or
// values the check rejects.
CsvGrid read_csv_grid(const std::filesystem::path& path,
                      const std::function<std::string(double)>& check = {});

}  // namespace cellmatrix
