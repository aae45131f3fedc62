// Cell traction: the nodal loads that the cells exert on the substrate mesh (thesis §2.4.3,
// §3.4.3, §4.4.2, appendix A; model-spec §4).
//
// Mesh and nodes (model-spec §1, substrate/elastic_problem.hpp): the lattice of nx × ny sites
// has (nx+1)(ny+1) nodes, the site corners; node (i, j) has index i + j·(nx+1) and sits at
// (i·Δx, j·Δx); site (x, y) is the square with corners (x, y), (x+1, y), (x+1, y+1), (x, y+1).
//
// Cell nodes: an INTERIOR node (0 < i < nx, 0 < j < ny) belongs to every cell that holds at
// least one of its four surrounding sites (x−1|x, y−1|y); a node may belong to several cells
// and then receives the sum of their forces. Nodes on the lattice border belong to no cell:
// they neither receive a force nor are they pulled on (the original code never lets a cell
// reach them, and the substrate fixes them). Nodes outside every cell get zero.
//
// Units: forces are per metre of substrate thickness (N/m), as the FEM integrates per unit
// thickness (model-spec §3); positions in metres.
//
// Periodic lattices: the substrate mesh has no periodic wrap, so sites are taken at their
// real positions and a cell crossing a periodic seam is not unwrapped; the registry's
// factories refuse periodic lattices (register_traction.hpp).
#pragma once

#include <span>
#include <string_view>

#include "cellmatrix/core/tensor.hpp"
#include "cellmatrix/cpm/cpm_state.hpp"

namespace cellmatrix {

class TractionModel {
 public:
  virtual ~TractionModel() = default;
  virtual std::string_view name() const = 0;
  // Overwrites nodal_force (size (nx+1)(ny+1), node i + j·(nx+1)) with the force on every
  // node, zero outside cells. Throws std::invalid_argument for a span of another size.
  virtual void compute(const CpmState& state, std::span<Vec2> nodal_force) const = 0;
};

// (nx+1)(ny+1) for the state's lattice.
inline std::size_t traction_node_count(const Lattice& lattice) {
  return static_cast<std::size_t>(lattice.width() + 1) *
         static_cast<std::size_t>(lattice.height() + 1);
}

}  // namespace cellmatrix
