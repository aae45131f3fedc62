#include "cellmatrix/morphometry/energy_ledger.hpp"

namespace cellmatrix::morphometry {

void CumulativeEnergy::record(std::int64_t mcs, const SweepStatistics& totals) {
  if (series_.empty()) reference_ = totals.accepted_delta_energy;
  series_.push_back({mcs, totals.accepted_delta_energy - reference_});
}

}  // namespace cellmatrix::morphometry
