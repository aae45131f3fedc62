#include "cellmatrix/analysis/cell_table_observer.hpp"

#include <sstream>
#include <string>
#include <vector>

namespace cellmatrix {

namespace {

std::vector<std::string> split_header(const std::string& header) {
  std::vector<std::string> columns;
  std::stringstream in(header);
  std::string column;
  while (std::getline(in, column, ',')) columns.push_back(column);
  return columns;
}

}  // namespace

CellTableObserver::CellTableObserver(const std::filesystem::path& path, double seconds_per_mcs)
    : writer_(path, split_header(kCellTableHeader)), seconds_per_mcs_(seconds_per_mcs) {}

void CellTableObserver::observe(const Observation& observation) {
  const CellRegistry& cells = observation.state.cells();
  const double time_s = static_cast<double>(observation.mcs) * seconds_per_mcs_;
  for (CellId c = 1; c < cells.cell_count(); ++c) {
    const CellMoments& m = cells.moments(c);
    if (m.area == 0) continue;
    const CellShape s = cells.shape(c);
    const CsvValue time = seconds_per_mcs_ > 0 ? CsvValue(time_s) : CsvValue(std::string_view());
    writer_.row({observation.mcs, c, cells.kinds()[cells.kind(c)].name, m.area, m.perimeter,
                 s.centroid_x, s.centroid_y, s.length, s.eccentricity, s.orientation_deg, time});
  }
  writer_.flush();
}

void CellTableObserver::finish() {
  writer_.finalize();
}

}  // namespace cellmatrix
