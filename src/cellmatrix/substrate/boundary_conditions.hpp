// Boundary conditions of the substrate.
//
// * Fixed border (thesis §2.4.2): every border node has u = 0 — fixed_border() in
//   elastic_problem.hpp.
// * Uniaxial static stretch (ch. 3): a uniform boundary stress σ·d⊗d, d = (−sin θ, cos θ)
//   (θ = 0° pulls along y, θ = 90° along −x/x), applied as consistent nodal loads: each border
//   edge of length Δx with outward normal n carries σ·Δx·d(d·n) per unit thickness, shared
//   equally by its two end nodes (so corner nodes get half from each of their two sides). This
//   is what the original code does (model-spec §3). The original then applies no Dirichlet
//   condition at all (K is singular up to rigid motions; its CG still converges because the
//   loads balance); cellmatrix instead pins the three rigid-body modes with a minimal set of
//   DOFs (both DOFs of the centre node, the y DOF of the node right of it), which carry no
//   reaction for balanced loads, so the strains are the same.
#pragma once

#include <cstdint>
#include <vector>

#include "cellmatrix/core/tensor.hpp"
#include "cellmatrix/substrate/elastic_problem.hpp"

namespace cellmatrix {

// The axis of a stretch at `angle_deg` (the scenario's stretch_angle_deg: direction
// (−sin θ, cos θ), 0° = along y), as an angle from +x in [0, 180): 90° + θ, modulo 180.
double stretch_axis_deg(double angle_deg);

// Nodal loads (N/m, two per node: x, y) of the uniaxial stretch, added to `load`.
void add_uniaxial_stretch_loads(const StructuredMesh& mesh, double stress_pa, double angle_deg,
                                std::vector<double>& load);

// The minimal set of fixed DOFs removing translations and the rotation.
std::vector<std::uint8_t> pinned_rigid_modes(const StructuredMesh& mesh);

}  // namespace cellmatrix
