#include "cellmatrix/traction/centroid_traction.hpp"

#include <stdexcept>
#include <vector>

#include "cellmatrix/traction/cell_nodes.hpp"

namespace cellmatrix {

CentroidTraction::CentroidTraction(CentroidParams params) : params_(params) {
  if (!(params_.thickness_m > 0.0) || !(params_.spacing_m > 0.0)) {
    throw std::invalid_argument("centroid traction: thickness and spacing must be positive");
  }
}

void CentroidTraction::compute(const CpmState& state, std::span<Vec2> nodal_force) const {
  const Lattice& lattice = state.lattice();
  const CellRegistry& cells = state.cells();
  traction_detail::prepare_output(lattice, nodal_force);
  const CellId cell_count = cells.cell_count();
  traction_detail::NodeSums sums;
  traction_detail::sum_cell_nodes(lattice, cell_count, sums);

  // Per cell, in node units: n_c·X_c (the "pull centre" times the node count).
  std::vector<double> centre_x(cell_count, 0.0);
  std::vector<double> centre_y(cell_count, 0.0);
  for (CellId c = 1; c < cell_count; ++c) {
    if (params_.center == CentroidKind::kNodeMean) {
      centre_x[c] = static_cast<double>(sums.sum_i[c]);
      centre_y[c] = static_cast<double>(sums.sum_j[c]);
    } else {
      const CellMoments& m = cells.moments(c);
      if (m.area == 0) continue;
      const double n = static_cast<double>(sums.count[c]);
      const double area = static_cast<double>(m.area);
      centre_x[c] = n * (static_cast<double>(m.sum_x) / area + 0.5);
      centre_y[c] = n * (static_cast<double>(m.sum_y) / area + 0.5);
    }
  }

  const double scale = params_.traction / params_.thickness_m * params_.spacing_m;
  const int nx = lattice.width();
  const int ny = lattice.height();
  for (int j = 1; j < ny; ++j) {
    const CellId* below = traction_detail::site_row(lattice, j - 1);
    const CellId* above = traction_detail::site_row(lattice, j);
    Vec2* row = nodal_force.data() + static_cast<std::ptrdiff_t>(j) * (nx + 1);
    for (int i = 1; i < nx; ++i) {
      const traction_detail::NodeCells around = traction_detail::cells_around(below, above, i);
      for (int k = 0; k < around.count; ++k) {
        const CellId c = around.id[k];
        if (params_.center == CentroidKind::kNodeMean) {
          // Integer differences first, as in FmaTraction: exactly balanced.
          row[i].x += scale * static_cast<double>(sums.sum_i[c] - sums.count[c] * i);
          row[i].y += scale * static_cast<double>(sums.sum_j[c] - sums.count[c] * j);
        } else {
          const double n = static_cast<double>(sums.count[c]);
          row[i].x += scale * (centre_x[c] - n * i);
          row[i].y += scale * (centre_y[c] - n * j);
        }
      }
    }
  }
}

}  // namespace cellmatrix
