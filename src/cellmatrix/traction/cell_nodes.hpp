// Internal helpers shared by the traction models: which cells own an interior node, and the
// node lists of every cell (see traction_model.hpp for the membership rule).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "cellmatrix/core/tensor.hpp"
#include "cellmatrix/lattice/lattice.hpp"

namespace cellmatrix::traction_detail {

// The distinct cells (medium excluded) among the four sites around one node.
struct NodeCells {
  std::array<CellId, 4> id{};
  int count = 0;
};

// Sites (i−1, j−1), (i, j−1) come from row `below` (site row j−1), (i−1, j), (i, j) from row
// `above` (site row j); both are row pointers at x = 0 into the padded lattice storage.
inline NodeCells cells_around(const CellId* below, const CellId* above, int i) {
  const CellId c[4] = {below[i - 1], below[i], above[i - 1], above[i]};
  NodeCells out;
  // Fast paths: all medium (most nodes) and all one cell (cell interiors). Interior nodes
  // never see kOutsideLattice.
  if ((c[0] | c[1] | c[2] | c[3]) == kMediumCell) return out;
  if (c[0] == c[1] && c[0] == c[2] && c[0] == c[3] && c[0] != kOutsideLattice) {
    out.id[0] = c[0];
    out.count = 1;
    return out;
  }
  for (int k = 0; k < 4; ++k) {
    if (c[k] == kMediumCell || c[k] == kOutsideLattice) continue;
    bool seen = false;
    for (int m = 0; m < out.count; ++m) seen = seen || out.id[m] == c[k];
    if (!seen) out.id[out.count++] = c[k];
  }
  return out;
}

inline const CellId* site_row(const Lattice& lattice, int y) {
  return lattice.data() + lattice.index(0, y);
}

// Throws std::invalid_argument unless nodal_force has (nx+1)(ny+1) entries; zeroes it.
void prepare_output(const Lattice& lattice, std::span<Vec2> nodal_force);

struct NodeCoord {
  std::int32_t i = 0;
  std::int32_t j = 0;
};

// (node, cell) for every interior node and every cell it belongs to, in increasing node
// index (one pass over the nodes). `buffer` is grown as needed and never shrunk; the result
// views its first entries.
struct NodeCell {
  std::int32_t i;
  std::int32_t j;
  CellId cell;
};
std::span<const NodeCell> collect_node_cells(const Lattice& lattice, std::vector<NodeCell>& buffer);

// Nodes of every cell, compressed by cell id: the nodes of cell c are
// nodes[begin[c] .. begin[c + 1]), in increasing node index. begin has cell_count + 1 entries.
struct CellNodeLists {
  std::vector<std::int32_t> begin;
  std::vector<NodeCoord> nodes;
};
void gather_cell_nodes(std::span<const NodeCell> entries, CellId cell_count, CellNodeLists& out);

// Per cell: number of nodes and the sums of their integer coordinates (node units).
struct NodeSums {
  std::vector<std::int64_t> count;
  std::vector<std::int64_t> sum_i;
  std::vector<std::int64_t> sum_j;
};
void sum_cell_nodes(std::span<const NodeCell> entries, CellId cell_count, NodeSums& out);

// Buffers a model keeps between calls (allocating ~10⁵-entry vectors per MCS costs page
// faults comparable to the computation itself).
struct Scratch {
  std::vector<NodeCell> entries;
  CellNodeLists lists;
  NodeSums sums;
  std::vector<double> per_cell_x;
  std::vector<double> per_cell_y;
};

}  // namespace cellmatrix::traction_detail
