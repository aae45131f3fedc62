#include "cellmatrix/traction/centroid_traction.hpp"

#include <memory>
#include <stdexcept>
#include <vector>

#include "cellmatrix/traction/cell_nodes.hpp"

namespace cellmatrix {

CentroidTraction::~CentroidTraction() = default;

CentroidTraction::CentroidTraction(CentroidParams params)
    : params_(params), scratch_(std::make_unique<traction_detail::Scratch>()) {
  if (!(params_.thickness_m > 0.0) || !(params_.spacing_m > 0.0)) {
    throw std::invalid_argument("centroid traction: thickness and spacing must be positive");
  }
}

void CentroidTraction::compute(const CpmState& state, std::span<Vec2> nodal_force) const {
  const Lattice& lattice = state.lattice();
  const CellRegistry& cells = state.cells();
  traction_detail::prepare_output(lattice, nodal_force);
  const CellId cell_count = cells.cell_count();
  const std::span<const traction_detail::NodeCell> entries =
      traction_detail::collect_node_cells(lattice, scratch_->entries);
  traction_detail::NodeSums& sums = scratch_->sums;
  traction_detail::sum_cell_nodes(entries, cell_count, sums);

  // Per cell, in node units: n_c·X_c (the pull centre times the node count).
  std::vector<double>& centre_x = scratch_->per_cell_x;
  std::vector<double>& centre_y = scratch_->per_cell_y;
  centre_x.assign(cell_count, 0.0);
  centre_y.assign(cell_count, 0.0);
  if (params_.center == CentroidKind::kSiteCentroid) {
    for (CellId c = 1; c < cell_count; ++c) {
      const CellMoments& m = cells.moments(c);
      if (m.area == 0) continue;
      const double n = static_cast<double>(sums.count[c]);
      const double area = static_cast<double>(m.area);
      centre_x[c] = n * (static_cast<double>(m.sum_x) / area + 0.5);
      centre_y[c] = n * (static_cast<double>(m.sum_y) / area + 0.5);
    }
  }

  const double scale = params_.traction / params_.thickness_m * params_.spacing_m;
  const int nodes_x = lattice.width() + 1;
  for (const traction_detail::NodeCell& e : entries) {
    const CellId c = e.cell;
    Vec2& f = nodal_force[static_cast<std::size_t>(e.i + e.j * nodes_x)];
    if (params_.center == CentroidKind::kNodeMean) {
      // Integer differences first, as in FmaTraction: exactly balanced.
      f.x += scale * static_cast<double>(sums.sum_i[c] - sums.count[c] * e.i);
      f.y += scale * static_cast<double>(sums.sum_j[c] - sums.count[c] * e.j);
    } else {
      const double n = static_cast<double>(sums.count[c]);
      f.x += scale * (centre_x[c] - n * e.i);
      f.y += scale * (centre_y[c] - n * e.j);
    }
  }
}

}  // namespace cellmatrix
