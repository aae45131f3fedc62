#include "cellmatrix/analysis/adhesion_table_observer.hpp"

#include <string>
#include <vector>

namespace cellmatrix {

namespace {
constexpr int kAdhesionBins = 10;

std::vector<std::string> adhesion_header() {
  std::vector<std::string> h = {"mcs", "time_s", "cell", "sites", "mature_sites", "sum_n", "pool"};
  for (int b = 0; b < kAdhesionBins; ++b) h.push_back("hist_" + std::to_string(b));
  return h;
}
}  // namespace

AdhesionTableObserver::AdhesionTableObserver(const std::filesystem::path& path,
                                             const FocalAdhesionModel& model)
    : model_(model), writer_(path, adhesion_header()) {}

void AdhesionTableObserver::observe(const Observation& observation) {
  const double time_s = static_cast<double>(observation.mcs) * model_.params().fa_time_s;
  std::vector<CsvValue> row;
  for (const CellAdhesionSummary& c : model_.summarise(observation.state, kAdhesionBins)) {
    if (c.sites == 0) continue;
    row.assign({observation.mcs, time_s, c.cell, c.sites, c.mature_sites, c.total, c.pool});
    for (std::int64_t count : c.histogram) row.emplace_back(count);
    writer_.row(row);
  }
  writer_.flush();
}

void AdhesionTableObserver::finish() {
  writer_.finalize();
}

}  // namespace cellmatrix
