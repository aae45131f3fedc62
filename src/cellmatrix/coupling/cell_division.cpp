#include "cellmatrix/coupling/cell_division.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "cellmatrix/core/checkpoint_archive.hpp"

namespace cellmatrix {
namespace {

// Offset of `coordinate` from `centre` along an axis, the nearest image on a periodic one.
double axis_offset(int coordinate, double centre, int period) {
  double d = coordinate - centre;
  if (period > 0) d -= period * std::round(d / period);
  return d;
}

// Whether the sites of `sites` (sorted) with side[k] == half form one connected patch.
bool half_is_connected(const Lattice& lattice, const std::vector<SiteIndex>& sites,
                       const std::vector<std::uint8_t>& side, std::uint8_t half,
                       const std::vector<SiteIndex>& adjacency) {
  const auto slot_of = [&](SiteIndex site) -> std::ptrdiff_t {
    const auto it = std::lower_bound(sites.begin(), sites.end(), site);
    if (it == sites.end() || *it != site) return -1;
    return it - sites.begin();
  };
  std::vector<std::uint8_t> reached(sites.size(), 0);
  std::vector<std::size_t> queue;
  std::size_t members = 0;
  for (std::size_t k = 0; k < sites.size(); ++k) {
    if (side[k] != half) continue;
    ++members;
    if (queue.empty()) {
      queue.push_back(k);
      reached[k] = 1;
    }
  }
  std::size_t count = 0;
  while (!queue.empty()) {
    const std::size_t k = queue.back();
    queue.pop_back();
    ++count;
    for (const SiteIndex offset : adjacency) {
      const SiteIndex neighbour = lattice.real_site(sites[k] + offset);
      if (neighbour < 0) continue;
      const std::ptrdiff_t slot = slot_of(neighbour);
      if (slot < 0 || side[slot] != half || reached[slot]) continue;
      reached[slot] = 1;
      queue.push_back(static_cast<std::size_t>(slot));
    }
  }
  return count == members;
}

std::vector<SiteIndex> adjacency_offsets(const Lattice& lattice, bool diagonal) {
  std::vector<SiteIndex> offsets;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      if ((dx == 0 && dy == 0) || (!diagonal && dx != 0 && dy != 0)) continue;
      offsets.push_back(lattice.padded_offset({dx, dy}));
    }
  }
  return offsets;
}

}  // namespace

CellId divide_cell(CpmState& state, CellId mother, const std::vector<SiteIndex>& sites,
                   bool diagonal_connectivity) {
  const Lattice& lattice = state.lattice();
  const CellShape shape = state.cells().shape(mother);
  const double axis = shape.orientation_deg * std::numbers::pi / 180.0;
  const double ex = std::cos(axis), ey = std::sin(axis);
  const int period_x = lattice.boundary_x() == Boundary::kPeriodic ? lattice.width() : 0;
  const int period_y = lattice.boundary_y() == Boundary::kPeriodic ? lattice.height() : 0;
  std::vector<std::uint8_t> side(sites.size(), 0);
  std::size_t positive = 0;
  for (std::size_t k = 0; k < sites.size(); ++k) {
    const double dx = axis_offset(lattice.x_of(sites[k]), shape.centroid_x, period_x);
    const double dy = axis_offset(lattice.y_of(sites[k]), shape.centroid_y, period_y);
    side[k] = dx * ex + dy * ey > 0.0 ? 1 : 0;
    positive += side[k];
  }
  if (positive == 0 || positive == sites.size()) return kMediumCell;
  const std::vector<SiteIndex> adjacency = adjacency_offsets(lattice, diagonal_connectivity);
  if (!half_is_connected(lattice, sites, side, 0, adjacency) ||
      !half_is_connected(lattice, sites, side, 1, adjacency)) {
    return kMediumCell;
  }
  const CellId daughter = state.add_cell(state.cells().kind(mother));
  for (std::size_t k = 0; k < sites.size(); ++k) {
    if (side[k]) state.copy_site(sites[k], daughter);
  }
  const double half_target = 0.5 * state.cells().target_area(mother);
  state.cells().set_target_area(mother, half_target);
  state.cells().set_target_area(daughter, half_target);
  return daughter;
}

ProliferationPhase::ProliferationPhase(ProliferationParams params) : params_(std::move(params)) {}

void ProliferationPhase::apply(SimulationContext& context) {
  CpmState& state = context.state;
  CellRegistry& cells = state.cells();
  const CellId existing = cells.cell_count();
  std::vector<CellId> dividing;
  for (CellId c = 1; c < existing; ++c) {
    const KindId kind = cells.kind(c);
    const double division_area = params_.division_area[kind];
    const double cap = division_area > 0.0 ? division_area : std::numeric_limits<double>::max();
    if (params_.growth_rate[kind] > 0.0) {
      cells.set_target_area(c, std::min(cells.target_area(c) + params_.growth_rate[kind], cap));
    }
    if (division_area > 0.0 && cells.area(c) >= division_area) dividing.push_back(c);
  }
  if (dividing.empty()) return;
  // One scan of the lattice gathers the sites of every dividing cell, in index order.
  std::vector<int> slot(static_cast<std::size_t>(existing), -1);
  for (std::size_t k = 0; k < dividing.size(); ++k) slot[dividing[k]] = static_cast<int>(k);
  std::vector<std::vector<SiteIndex>> sites(dividing.size());
  const Lattice& lattice = state.lattice();
  for (std::int64_t n = 0; n < lattice.site_count(); ++n) {
    const SiteIndex site = lattice.index_of_nth(n);
    if (const int k = slot[lattice.at(site)]; k >= 0) sites[k].push_back(site);
  }
  for (std::size_t k = 0; k < dividing.size(); ++k) {
    if (divide_cell(state, dividing[k], sites[k], params_.diagonal_connectivity) != kMediumCell) {
      ++divisions_;
    } else {
      ++postponed_;
    }
  }
}

void ProliferationPhase::save_state(CheckpointWriter& out) const {
  out.write(divisions_);
  out.write(postponed_);
}

void ProliferationPhase::load_state(CheckpointReader& in) {
  divisions_ = in.read<std::int64_t>();
  postponed_ = in.read<std::int64_t>();
}

}  // namespace cellmatrix
