// The cumulative energy H_cum(t) = H(t) − H(0) = Σ ΔH over the copies accepted up to MCS t
// (model-spec §8): the energy ledger the sampler keeps (SweepStatistics::accepted_delta_energy,
// running totals in CpmSweep::totals()) sampled over time. It equals the change of the total
// energy exactly for the terms that have one; a directional term (durotaxis, eq. 2.8) has no
// H, and its ΔH is part of the ledger (ARCHITECTURE.md), so there H_cum is the accumulated
// ΔH rather than a difference of energies.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "cellmatrix/cpm/metropolis_sampler.hpp"

namespace cellmatrix::morphometry {

struct EnergyPoint {
  std::int64_t mcs = 0;
  double cumulative = 0.0;  // H(mcs) − H(first recorded mcs)
};

class CumulativeEnergy {
 public:
  // totals: the running sweep totals at `mcs`; the first record is the reference (H_cum = 0).
  void record(std::int64_t mcs, const SweepStatistics& totals);
  const std::vector<EnergyPoint>& series() const { return series_; }
  double current() const { return series_.empty() ? 0.0 : series_.back().cumulative; }
  // Checkpoints: the reference total and the series so far, restored as they were.
  double reference() const { return reference_; }
  void restore(double reference, std::vector<EnergyPoint> series) {
    reference_ = reference;
    series_ = std::move(series);
  }

 private:
  double reference_ = 0.0;
  std::vector<EnergyPoint> series_;
};

}  // namespace cellmatrix::morphometry
