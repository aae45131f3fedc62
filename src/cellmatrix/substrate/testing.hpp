// Test helper: a free plate under a uniaxial stretch along y, the fixture of the substrate,
// viscoelasticity and remodelling tests (a uniform stress σ, so the strain is σ/E everywhere).
#pragma once

#include <memory>
#include <vector>

#include "cellmatrix/substrate/boundary_conditions.hpp"
#include "cellmatrix/substrate/solver_registry.hpp"
#include "cellmatrix/substrate/substrate.hpp"

namespace cellmatrix {

// A width × height substrate (spacing 2.5 µm, E uniform, pinned rigid modes, direct solver)
// whose boundary load is the stretch σ along y; its fields are in `fields`.
struct StretchedPlate {
  StretchedPlate(int width, int height, double youngs_modulus, double poisson_ratio,
                 double stress_pa)
      : lattice(width, height, Boundary::kWall, Boundary::kWall, 2) {
    ElasticProblem problem;
    problem.mesh = {width, height, 2.5e-6};
    problem.poisson_ratio = poisson_ratio;
    problem.youngs_modulus = ElementModuli(width, height, youngs_modulus);
    problem.fixed = pinned_rigid_modes(problem.mesh);
    std::vector<double> load(static_cast<std::size_t>(problem.mesh.dof_count()), 0.0);
    add_uniaxial_stretch_loads(problem.mesh, stress_pa, 0.0, load);
    substrate = std::make_unique<Substrate>(std::move(problem), find_solver("direct")->make({}),
                                            add_substrate_fields(fields, LatticeGeometry(lattice)),
                                            std::move(load));
  }
  // One solve and the fields it gives.
  void solve() {
    substrate->solve();
    substrate->update_fields();
  }

  Lattice lattice;
  FieldRegistry fields;
  std::unique_ptr<Substrate> substrate;
};

}  // namespace cellmatrix
