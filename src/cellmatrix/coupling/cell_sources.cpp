#include "cellmatrix/coupling/cell_sources.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace cellmatrix {
namespace {

void check_per_kind(const std::vector<double>& values, const char* name, bool non_negative) {
  for (const double v : values) {
    if (!std::isfinite(v) || (non_negative && v < 0.0))
      throw std::invalid_argument(
          std::string("reaction-diffusion: ") + name +
          (non_negative ? " rates must be finite and >= 0" : " not finite"));
  }
  if (!values.empty() && values[0] != 0.0)
    throw std::invalid_argument(std::string("reaction-diffusion: ") + name +
                                "[0] (the medium) must be 0: only cell sites take part (eq. 6.10)");
}

}  // namespace

CellSources::CellSources(CellSourceParams params) : params_(std::move(params)) {
  if (!(params_.decay >= 0.0) || !std::isfinite(params_.decay))
    throw std::invalid_argument("reaction-diffusion: decay rate must be finite and >= 0");
  check_per_kind(params_.secretion, "secretion", false);
  check_per_kind(params_.uptake, "uptake", true);
}

double CellSources::max_rate() const {
  double max_uptake = 0.0;
  for (const double u : params_.uptake) max_uptake = std::max(max_uptake, u);
  return params_.decay + max_uptake;
}

bool CellSources::update(const CpmState& state, ReactionDiffusion& field) {
  if (state_ == &state && version_ == state.version()) return false;
  const Lattice& lattice = state.lattice();
  const LatticeGeometry& geometry = field.field().geometry();
  if (lattice.width() != geometry.width || lattice.height() != geometry.height ||
      lattice.halo() != geometry.halo)
    throw std::invalid_argument("reaction-diffusion: CPM lattice geometry differs from the field");
  const CellRegistry& cells = state.cells();
  const bool decay_medium = params_.decay_region != DecayRegion::kCells;
  const bool decay_cells = params_.decay_region != DecayRegion::kMedium;
  std::span<double> source = field.source();
  std::span<double> rate = field.rate();
  for (int y = 0; y < geometry.height; ++y) {
    for (int x = 0; x < geometry.width; ++x) {
      const SiteIndex i = geometry.index(x, y);
      const CellId id = lattice.at(i);
      double alpha = 0.0;
      double k = 0.0;
      if (id == kMediumCell) {
        if (decay_medium) k = params_.decay;
      } else {
        const KindId kind = cells.kind(id);
        if (kind < params_.secretion.size()) alpha = params_.secretion[kind];
        if (kind < params_.uptake.size()) k = params_.uptake[kind];
        if (decay_cells) k += params_.decay;
      }
      source[static_cast<std::size_t>(i)] = alpha;
      rate[static_cast<std::size_t>(i)] = k;
    }
  }
  field.rates_changed();
  state_ = &state;
  version_ = state.version();
  return true;
}

}  // namespace cellmatrix
