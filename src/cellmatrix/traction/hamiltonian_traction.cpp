#include "cellmatrix/traction/hamiltonian_traction.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "cellmatrix/traction/cell_nodes.hpp"

namespace cellmatrix {

HamiltonianTraction::HamiltonianTraction(HamiltonianTractionParams params, DeltaEnergy delta_energy)
    : params_(params), delta_energy_(std::move(delta_energy)) {
  if (!delta_energy_) throw std::invalid_argument("hamiltonian traction: no ΔH callable");
}

HamiltonianTraction::HamiltonianTraction(HamiltonianTractionParams params,
                                         const Hamiltonian& hamiltonian)
    : HamiltonianTraction(params,
                          [h = &hamiltonian](const CopyAttempt& attempt, const CpmState& state) {
                            return h->delta_energy(attempt, state);
                          }) {}

void HamiltonianTraction::compute(const CpmState& state, std::span<Vec2> nodal_force) const {
  const Lattice& lattice = state.lattice();
  traction_detail::prepare_output(lattice, nodal_force);
  const int nx = lattice.width();
  const int ny = lattice.height();
  const int nodes_x = nx + 1;

  // f = ½·Σ_d f_d·u_d, accumulated membrane by membrane (everything is linear in ΔĤ).
  const double w = params_.axis_weight == AxisWeight::kThesis ? 0.25 : 0.5;
  const double axis = 0.5 * w;   // per edge: f += ½·(−w·ΔĤ)·u
  const double diagonal = 0.25;  // ½·(−ΔĤ/√2)·(±1, ±1)/√2 = −ΔĤ/4·(±1, ±1)
  const auto add = [&](int i, int j, double fx, double fy) {
    if (i <= 0 || j <= 0 || i >= nx || j >= ny) return;  // border nodes get no force
    Vec2& f = nodal_force[static_cast<std::size_t>(i + j * nodes_x)];
    f.x += fx;
    f.y += fy;
  };
  struct Direction {
    int dx;
    int dy;
  };
  static constexpr Direction kDirections[4] = {{0, 1}, {1, 1}, {1, 0}, {1, -1}};

  for (int y = 0; y < ny; ++y) {
    for (int x = 0; x < nx; ++x) {
      const SiteIndex site = lattice.index(x, y);
      const CellId here = lattice.at(site);
      for (int d = 0; d < 4; ++d) {
        const int px = x + kDirections[d].dx;
        const int py = y + kDirections[d].dy;
        if (px >= nx || py < 0 || py >= ny) continue;
        const SiteIndex partner = lattice.index(px, py);
        const CellId there = lattice.at(partner);
        if (there == here) continue;
        // CopyAttempt's (dx, dy) is source − target.
        const CopyAttempt advance{
            site, partner, here, there, -kDirections[d].dx, -kDirections[d].dy};
        const CopyAttempt recede{partner, site, there, here, kDirections[d].dx, kDirections[d].dy};
        const double work =
            0.5 * (delta_energy_(advance, state) - delta_energy_(recede, state));  // ΔĤ
        switch (d) {
          case 0:  // N: horizontal edge from node (x, y+1) to (x+1, y+1)
            add(x, y + 1, 0.0, -axis * work);
            add(x + 1, y + 1, 0.0, -axis * work);
            break;
          case 1:  // NE: through node (x+1, y+1)
            add(x + 1, y + 1, -diagonal * work, -diagonal * work);
            break;
          case 2:  // E: vertical edge from node (x+1, y) to (x+1, y+1)
            add(x + 1, y, -axis * work, 0.0);
            add(x + 1, y + 1, -axis * work, 0.0);
            break;
          default:  // SE: sites (x, y) and (x+1, y−1) through node (x+1, y)
            add(x + 1, y, -diagonal * work, diagonal * work);
            break;
        }
      }
    }
  }
  if (params_.force_scale != 1.0) {
    for (Vec2& f : nodal_force) f = params_.force_scale * f;
  }
}

}  // namespace cellmatrix
