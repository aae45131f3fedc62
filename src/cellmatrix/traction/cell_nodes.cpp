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

std::span<const NodeCell> collect_node_cells(const Lattice& lattice,
                                             std::vector<NodeCell>& buffer) {
  const int nx = lattice.width();
  const int ny = lattice.height();
  // Writing through a raw pointer keeps the loop in registers (push_back's capacity check
  // does not); capacity for a whole row (≤ 4 entries per node) is ensured before each row.
  const auto row_bound = static_cast<std::size_t>(4 * std::max(nx - 1, 0));
  std::size_t count = 0;
  for (int j = 1; j < ny; ++j) {
    if (buffer.size() < count + row_bound) buffer.resize(2 * (count + row_bound));
    NodeCell* const row_start = buffer.data() + count;
    NodeCell* out = row_start;
    const CellId* below = site_row(lattice, j - 1);
    const CellId* above = site_row(lattice, j);
    // The left pair of sites is the previous node's right pair: two loads per node.
    CellId below_left = below[0];
    CellId above_left = above[0];
    for (int i = 1; i < nx; ++i) {
      const CellId below_right = below[i];
      const CellId above_right = above[i];
      if ((below_left | below_right | above_left | above_right) != kMediumCell) {
        if (below_left == below_right && below_left == above_left && below_left == above_right) {
          *out++ = {i, j, below_left};
        } else {
          const NodeCells around = cells_around(below, above, i);
          for (int k = 0; k < around.count; ++k) *out++ = {i, j, around.id[k]};
        }
      }
      below_left = below_right;
      above_left = above_right;
    }
    count += static_cast<std::size_t>(out - row_start);
  }
  return {buffer.data(), count};
}

void gather_cell_nodes(std::span<const NodeCell> entries, CellId cell_count, CellNodeLists& out) {
  // Counting sort by cell, stable (node order kept within a cell).
  out.begin.assign(static_cast<std::size_t>(cell_count) + 1, 0);
  for (const NodeCell& e : entries) ++out.begin[e.cell + 1];
  for (std::size_t c = 1; c < out.begin.size(); ++c) out.begin[c] += out.begin[c - 1];
  out.nodes.resize(entries.size());
  // begin[c] serves as the write cursor of cell c and ends at the start of cell c + 1.
  for (const NodeCell& e : entries) {
    out.nodes[static_cast<std::size_t>(out.begin[e.cell]++)] = {e.i, e.j};
  }
  for (std::size_t c = out.begin.size() - 1; c > 0; --c) out.begin[c] = out.begin[c - 1];
  out.begin[0] = 0;
}

void sum_cell_nodes(std::span<const NodeCell> entries, CellId cell_count, NodeSums& out) {
  out.count.assign(cell_count, 0);
  out.sum_i.assign(cell_count, 0);
  out.sum_j.assign(cell_count, 0);
  for (const NodeCell& e : entries) {
    ++out.count[e.cell];
    out.sum_i[e.cell] += e.i;
    out.sum_j[e.cell] += e.j;
  }
}

}  // namespace cellmatrix::traction_detail
