#include "cellmatrix/traction/fma_traction.hpp"

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "cellmatrix/traction/cell_nodes.hpp"

namespace cellmatrix {

using traction_detail::cells_around;
using traction_detail::site_row;

FmaTraction::FmaTraction(FmaParams params) : params_(params) {
  if (!(params_.thickness_m > 0.0) || !(params_.spacing_m > 0.0)) {
    throw std::invalid_argument("fma traction: thickness and spacing must be positive");
  }
}

void FmaTraction::compute(const CpmState& state, std::span<Vec2> nodal_force) const {
  traction_detail::prepare_output(state.lattice(), nodal_force);
  if (params_.line_of_sight) {
    compute_line_of_sight(state, nodal_force);
  } else {
    compute_all_pairs(state, nodal_force);
  }
}

// F_i = μ_t·Σ_j (x_j − x_i) = μ_t·Δx·(S_c − n_c·(i, j)), S_c the sum of the cell's integer
// node coordinates: two passes over the nodes, no pair loop.
void FmaTraction::compute_all_pairs(const CpmState& state, std::span<Vec2> nodal_force) const {
  const Lattice& lattice = state.lattice();
  const CellRegistry& cells = state.cells();
  const CellId cell_count = cells.cell_count();
  traction_detail::NodeSums sums;
  traction_detail::sum_cell_nodes(lattice, cell_count, sums);

  const double base = params_.traction / params_.thickness_m * params_.spacing_m;
  std::vector<double> scale(cell_count, base);
  if (params_.divide_by_area) {
    for (CellId c = 1; c < cell_count; ++c) {
      if (cells.area(c) > 0) scale[c] = base / static_cast<double>(cells.area(c));
    }
  }

  const int nx = lattice.width();
  const int ny = lattice.height();
  for (int j = 1; j < ny; ++j) {
    const CellId* below = site_row(lattice, j - 1);
    const CellId* above = site_row(lattice, j);
    Vec2* row = nodal_force.data() + static_cast<std::ptrdiff_t>(j) * (nx + 1);
    for (int i = 1; i < nx; ++i) {
      const traction_detail::NodeCells around = cells_around(below, above, i);
      for (int k = 0; k < around.count; ++k) {
        const CellId c = around.id[k];
        const std::int64_t fx = sums.sum_i[c] - sums.count[c] * i;
        const std::int64_t fy = sums.sum_j[c] - sums.count[c] * j;
        row[i].x += scale[c] * static_cast<double>(fx);
        row[i].y += scale[c] * static_cast<double>(fy);
      }
    }
  }
}

// Per cell: copy its bounding box into a local bitmap, then test every unordered pair of its
// nodes once with segment_in_cell() and add ±d to the two ends.
void FmaTraction::compute_line_of_sight(const CpmState& state, std::span<Vec2> nodal_force) const {
  const Lattice& lattice = state.lattice();
  const CellRegistry& cells = state.cells();
  const CellId cell_count = cells.cell_count();
  traction_detail::CellNodeLists lists;
  traction_detail::gather_cell_nodes(lattice, cell_count, lists);

  const double base = params_.traction / params_.thickness_m * params_.spacing_m;
  const int nodes_x = lattice.width() + 1;
  std::vector<std::uint8_t> bitmap;
  std::vector<std::int32_t> local_i;
  std::vector<std::int32_t> local_j;
  std::vector<std::int64_t> sum_x;
  std::vector<std::int64_t> sum_y;

  for (CellId c = 1; c < cell_count; ++c) {
    const auto first = static_cast<std::size_t>(lists.begin[c]);
    const auto n = static_cast<std::size_t>(lists.begin[c + 1]) - first;
    if (n < 2) continue;
    const traction_detail::NodeCoord* nodes = lists.nodes.data() + first;

    int i0 = nodes[0].i, i1 = nodes[0].i, j0 = nodes[0].j, j1 = nodes[0].j;
    for (std::size_t k = 1; k < n; ++k) {
      i0 = std::min(i0, nodes[k].i);
      i1 = std::max(i1, nodes[k].i);
      j0 = std::min(j0, nodes[k].j);
      j1 = std::max(j1, nodes[k].j);
    }
    // Sites x in [i0 − 1, i1 − 1 + 1], y in [j0 − 1, j1]: every site a segment between two
    // of the nodes can test. Interior nodes keep them inside the lattice.
    const int ox = i0 - 1;
    const int oy = j0 - 1;
    const int width = i1 - i0 + 2;
    const int height = j1 - j0 + 2;
    bitmap.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0);
    for (int y = 0; y < height; ++y) {
      const CellId* row = site_row(lattice, oy + y) + ox;
      std::uint8_t* out = bitmap.data() + static_cast<std::ptrdiff_t>(y) * width;
      for (int x = 0; x < width; ++x) out[x] = row[x] == c ? 1 : 0;
    }
    const std::uint8_t* bits = bitmap.data();
    const auto in_cell = [bits, width](int x, int y) { return bits[y * width + x] != 0; };

    local_i.resize(n);
    local_j.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      local_i[k] = nodes[k].i - ox;
      local_j[k] = nodes[k].j - oy;
    }
    sum_x.assign(n, 0);
    sum_y.assign(n, 0);
    for (std::size_t a = 0; a + 1 < n; ++a) {
      const int ax = local_i[a];
      const int ay = local_j[a];
      std::int64_t ax_sum = 0;
      std::int64_t ay_sum = 0;
      for (std::size_t b = a + 1; b < n; ++b) {
        const int bx = local_i[b];
        const int by = local_j[b];
        if (!segment_in_cell(ax, ay, bx, by, in_cell)) continue;
        ax_sum += bx - ax;
        ay_sum += by - ay;
        sum_x[b] -= bx - ax;
        sum_y[b] -= by - ay;
      }
      sum_x[a] += ax_sum;
      sum_y[a] += ay_sum;
    }

    const double scale = params_.divide_by_area ? base / static_cast<double>(cells.area(c)) : base;
    for (std::size_t k = 0; k < n; ++k) {
      Vec2& f = nodal_force[static_cast<std::size_t>(nodes[k].i + nodes[k].j * nodes_x)];
      f.x += scale * static_cast<double>(sum_x[k]);
      f.y += scale * static_cast<double>(sum_y[k]);
    }
  }
}

}  // namespace cellmatrix
