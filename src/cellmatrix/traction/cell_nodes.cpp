#include "cellmatrix/traction/cell_nodes.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "cellmatrix/traction/traction_model.hpp"

namespace cellmatrix::traction_detail {

void prepare_output(const Lattice& lattice, std::span<Vec2> nodal_force) {
  if (nodal_force.size() != traction_node_count(lattice)) {
    throw std::invalid_argument("traction: nodal force span has " +
                                std::to_string(nodal_force.size()) + " entries, the mesh has " +
                                std::to_string(traction_node_count(lattice)) + " nodes");
  }
  std::fill(nodal_force.begin(), nodal_force.end(), Vec2{});
}

void gather_cell_nodes(const Lattice& lattice, CellId cell_count, CellNodeLists& out) {
  const int nx = lattice.width();
  const int ny = lattice.height();
  out.begin.assign(static_cast<std::size_t>(cell_count) + 1, 0);
  // Pass 1: count the nodes of every cell (shifted by one for the prefix sum).
  for (int j = 1; j < ny; ++j) {
    const CellId* below = site_row(lattice, j - 1);
    const CellId* above = site_row(lattice, j);
    for (int i = 1; i < nx; ++i) {
      const NodeCells cells = cells_around(below, above, i);
      for (int k = 0; k < cells.count; ++k) ++out.begin[cells.id[k] + 1];
    }
  }
  for (std::size_t c = 1; c < out.begin.size(); ++c) out.begin[c] += out.begin[c - 1];
  out.nodes.resize(static_cast<std::size_t>(out.begin.back()));
  // Pass 2: fill, using begin[c] as the write cursor of cell c, then shift back.
  for (int j = 1; j < ny; ++j) {
    const CellId* below = site_row(lattice, j - 1);
    const CellId* above = site_row(lattice, j);
    for (int i = 1; i < nx; ++i) {
      const NodeCells cells = cells_around(below, above, i);
      for (int k = 0; k < cells.count; ++k) {
        out.nodes[static_cast<std::size_t>(out.begin[cells.id[k]]++)] = {i, j};
      }
    }
  }
  for (std::size_t c = out.begin.size() - 1; c > 0; --c) out.begin[c] = out.begin[c - 1];
  out.begin[0] = 0;
}

void sum_cell_nodes(const Lattice& lattice, CellId cell_count, NodeSums& out) {
  const int nx = lattice.width();
  const int ny = lattice.height();
  out.count.assign(cell_count, 0);
  out.sum_i.assign(cell_count, 0);
  out.sum_j.assign(cell_count, 0);
  for (int j = 1; j < ny; ++j) {
    const CellId* below = site_row(lattice, j - 1);
    const CellId* above = site_row(lattice, j);
    for (int i = 1; i < nx; ++i) {
      const NodeCells cells = cells_around(below, above, i);
      for (int k = 0; k < cells.count; ++k) {
        const CellId c = cells.id[k];
        ++out.count[c];
        out.sum_i[c] += i;
        out.sum_j[c] += j;
      }
    }
  }
}

}  // namespace cellmatrix::traction_detail
