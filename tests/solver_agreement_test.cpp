// Substrate solvers agree on a realistic load (issue 3 §6, §7): the traction of a grown
// chapter 2 network (150 × 150 sites, ≈110 cells, 40 MCS of the coupled model), solved with
// each solver from a zero start; strains compared element by element against the direct
// (exact) solution, relative to the largest strain:
//   multigrid at its default tolerance (1e-8)   ≤ 1e-6   (the agreement criterion)
//   multigrid at tolerance 1e-5                 ≤ 1e-3   (the accuracy target; the
//                                                         benchmark's setting at 1000 × 1000)
//   original Jacobi PCG, ψ = 1e-5               reported only (model-spec: ~1 % error)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cellmatrix/scenario/scenario.hpp"

namespace cellmatrix {
namespace {

TEST(SolverAgreement, MultigridMatchesDirectOnANetworkLoad) {
  ScenarioOptions options;
  options.overrides = {"lattice.width=150", "lattice.height=150", "substrate.solver=direct"};
  Simulation simulation =
      build_simulation(load_scenario(CELLMATRIX_SOURCE_DIR "/scenarios/ch2/network.toml", options));
  simulation.run(40);
  const Substrate& substrate = *simulation.substrate();
  const ElasticProblem& problem = substrate.problem();
  const std::vector<double>& load = substrate.total_load();
  const std::vector<double>& exact = substrate.displacement();  // direct solver

  auto solve_with = [&](std::unique_ptr<LinearSolver> solver) {
    solver->setup(problem);
    std::vector<double> u(load.size(), 0.0);
    solver->solve(load, u);
    return u;
  };
  const StrainDifference mg_default =
      strain_difference(problem.mesh, exact, solve_with(make_multigrid_solver({1e-8, 1000})));
  const StrainDifference mg_loose =
      strain_difference(problem.mesh, exact, solve_with(make_multigrid_solver({1e-5, 1000})));
  const StrainDifference original =
      strain_difference(problem.mesh, exact, solve_with(make_jacobi_pcg_solver({1e-5, 100000})));
  const double max_strain = mg_default.max_strain;
  std::printf(
      "max strain %.3g; relative strain error: multigrid 1e-8 %.2g, multigrid 1e-5 %.2g, "
      "original Jacobi PCG %.2g\n",
      max_strain, mg_default.relative(), mg_loose.relative(), original.relative());
  ASSERT_GT(max_strain, 0.0);
  EXPECT_LE(mg_default.relative(), 1e-6);
  EXPECT_LE(mg_loose.relative(), 1e-3);
}

}  // namespace
}  // namespace cellmatrix
