#include "cellmatrix/morphometry/adhesion_histogram.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cellmatrix::morphometry {

SizeHistogram adhesion_size_histogram(const Lattice& lattice, const SiteField<double>& size,
                                      const HistogramOptions& options) {
  if (options.bins < 1 || !(options.bin_width > 0.0)) {
    throw std::invalid_argument("adhesion_size_histogram: needs bins ≥ 1 and a positive width");
  }
  SizeHistogram out;
  out.bin_width = options.bin_width;
  out.counts.assign(static_cast<std::size_t>(options.bins), 0);
  double total = 0.0;
  for (int y = 0; y < lattice.height(); ++y) {
    for (int x = 0; x < lattice.width(); ++x) {
      const CellId c = lattice.at(x, y);
      if (c == kMediumCell || (options.cell != kMediumCell && c != options.cell)) continue;
      const double n = size.at(x, y);
      if (n <= 0.0 && !options.include_empty) continue;
      const auto bin = static_cast<std::int64_t>(std::floor(std::max(n, 0.0) / options.bin_width));
      ++out.counts[static_cast<std::size_t>(std::min<std::int64_t>(bin, options.bins - 1))];
      ++out.sites;
      total += n;
    }
  }
  if (out.sites > 0) out.mean = total / static_cast<double>(out.sites);
  return out;
}

}  // namespace cellmatrix::morphometry
