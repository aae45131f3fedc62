// Matrix remodelling (matrix_remodelling.hpp): the density rule, the stiffness it gives the
// next solve, and a network that compacts its matrix while keeping Σρ.
#include "cellmatrix/coupling/matrix_remodelling.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "cellmatrix/scenario/scenario.hpp"
#include "cellmatrix/substrate/boundary_conditions.hpp"
#include "cellmatrix/substrate/solver_registry.hpp"
#include "cellmatrix/substrate/testing.hpp"

namespace cellmatrix {
namespace {

// A free 8 × 6 plate under 100 Pa along y on E₀ = 10 kPa (direct solver).
struct Plate : StretchedPlate {
  Plate()
      : StretchedPlate(8, 6, 10000.0, 0.45, 100.0),
        density(&fields.add<double>("matrix_density", LatticeGeometry(lattice), 1.0)) {}
  SiteField<double>* density;
};

void apply(MatrixRemodellingPhase& phase, FieldRegistry& fields, std::int64_t mcs) {
  CpmState state(Lattice(8, 6, Boundary::kWall, Boundary::kWall, 1),
                 CellRegistry({{"medium", 0.0}}, 0, 0), Neighbourhood::of_order(1));
  Hamiltonian hamiltonian;
  SimulationContext context{state, hamiltonian, fields, 1, mcs};
  phase.apply(context);
}

// The stretched plate's displacement spreads the matrix along y (it thins where the plate
// extends) but Σρ is kept to round-off, and ρ stays positive; then E = E₀·max(ρ, ρ_min)^m
// every `every` MCS, and the next solve uses it.
TEST(MatrixRemodelling, TheFlowKeepsTheMatrixMassAndSetsTheStiffness) {
  Plate plate;
  plate.substrate->solve();
  MatrixRemodellingPhase phase({0.5, 2.0, 5, 0.1}, *plate.substrate, *plate.density,
                               plate.fields.get<double>("youngs_modulus"));
  for (std::int64_t mcs = 0; mcs < 5; ++mcs) apply(phase, plate.fields, mcs);
  EXPECT_NEAR(plate.density->real_sum(), 48.0, 1e-12);
  double low = 1e9, high = 0.0;
  for (int y = 0; y < 6; ++y) {
    for (int x = 0; x < 8; ++x) {
      low = std::min(low, plate.density->at(x, y));
      high = std::max(high, plate.density->at(x, y));
      EXPECT_DOUBLE_EQ(plate.fields.get<double>("youngs_modulus").at(x, y),
                       10000.0 * std::pow(std::max(plate.density->at(x, y), 0.1), 2.0));
    }
  }
  EXPECT_GT(low, 0.0);
  EXPECT_LT(low, 1.0);  // the flow moved matrix: not uniform any more
  EXPECT_GT(high, 1.0);
}

// A uniform density, then a uniform stiffening by hand: the solve after moduli_changed() gives
// the free plate's strain σ/(E₀ρ^m), i.e. the solver was set up again on the new E.
TEST(MatrixRemodelling, TheNextSolveUsesTheRemodelledStiffness) {
  Plate plate;
  plate.substrate->solve();
  for (int y = 0; y < 6; ++y) {
    for (int x = 0; x < 8; ++x) plate.density->at(x, y) = 1.5;
  }
  // r = 0: no flow; the MCS with (mcs + 1) % every == 0 writes E = E₀·1.5².
  MatrixRemodellingPhase phase({0.0, 2.0, 1, 0.1}, *plate.substrate, *plate.density,
                               plate.fields.get<double>("youngs_modulus"));
  apply(phase, plate.fields, 0);
  plate.substrate->solve();
  plate.substrate->update_fields();
  const double stiffened = 10000.0 * 2.25;
  EXPECT_NEAR(plate.fields.get<SymTensor2>("strain_tensor").at(3, 2).yy, 100.0 / stiffened,
              1e-9 * 100.0 / stiffened);
}

const std::string kNetwork =
    std::string(CELLMATRIX_SOURCE_DIR) + "/scenarios/ch7/remodelling_network.toml";

// The network pulls its matrix together: after 60 MCS the density under the cells exceeds the
// density of the free matrix, and Σρ is what it was (the flow only moves matrix; 1e-9
// relative: round-off of 3600 sums over 60 MCS).
TEST(MatrixRemodelling, ANetworkCompactsItsMatrixAndKeepsItsMass) {
  const ScenarioOptions small{{"lattice.width=60", "lattice.height=60", "output.frame_every=0",
                               "output.cells_every=0", "output.metrics_every=0"},
                              {},
                              {}};
  Simulation sim = build_simulation(load_scenario(kNetwork, small));
  sim.run(60);
  const DensitySplit density =
      density_split(sim.fields().get<double>("matrix_density"), sim.state().lattice());
  EXPECT_NEAR(density.mean, 1.0, 1e-9);
  std::int64_t cell_sites = 0;  // both parts exist: cells and free matrix
  for (CellId c = 1; c < sim.state().cells().cell_count(); ++c) {
    cell_sites += sim.state().cells().area(c);
  }
  ASSERT_GT(cell_sites, 0);
  ASSERT_LT(cell_sites, 3600);
  EXPECT_GT(density.under_cells, density.free_matrix);
}

}  // namespace
}  // namespace cellmatrix
