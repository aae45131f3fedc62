// Focal-adhesion cluster-size distribution (thesis ch. 4, figs. 4.2–4.4): the histogram of the
// per-site cluster size N(x) (the "adhesion_size" field, adhesions/focal_adhesion_model.hpp,
// in units of integrin_unit) over the cell sites. Bin b counts N in [b·w, (b+1)·w); the last
// bin also takes everything above (the convention of CellAdhesionSummary::histogram, so that
// adhesions.csv and this agree for w = N_b / bins).
#pragma once

#include <cstdint>
#include <vector>

#include "cellmatrix/lattice/lattice.hpp"
#include "cellmatrix/lattice/site_field.hpp"

namespace cellmatrix::morphometry {

struct SizeHistogram {
  double bin_width = 0.0;
  std::vector<std::int64_t> counts;
  std::int64_t sites = 0;  // cell sites counted
  double mean = 0.0;       // mean N over them
};

struct HistogramOptions {
  double bin_width = 39.0;  // units of N (N_b/10 with the original's N_b = 390)
  int bins = 10;
  bool include_empty = true;  // count cell sites with N = 0 (in bin 0)
  CellId cell = kMediumCell;  // one cell only, or every cell (kMediumCell)
};

SizeHistogram adhesion_size_histogram(const Lattice& lattice, const SiteField<double>& size,
                                      const HistogramOptions& options = {});

}  // namespace cellmatrix::morphometry
