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

double max_strain_difference(const ElasticProblem& problem, const std::vector<double>& a,
                             const std::vector<double>& b, double& max_strain) {
  double diff = 0.0;
  max_strain = 0.0;
  for (int j = 0; j < problem.mesh.ny; ++j) {
    for (int i = 0; i < problem.mesh.nx; ++i) {
      const SymTensor2 ea = element_strain(problem.mesh, a, i, j);
      const SymTensor2 eb = element_strain(problem.mesh, b, i, j);
      max_strain = std::max({max_strain, std::abs(ea.xx), std::abs(ea.yy), std::abs(ea.xy)});
      diff = std::max(
          {diff, std::abs(ea.xx - eb.xx), std::abs(ea.yy - eb.yy), std::abs(ea.xy - eb.xy)});
    }
  }
  return diff;
}

TEST(SolverAgreement, MultigridMatchesDirectOnANetworkLoad) {
  ScenarioOptions options;
  options.overrides = {"lattice.width=150", "lattice.height=150"};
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
  double max_strain = 0;
  const double mg_default = max_strain_difference(
      problem, exact, solve_with(make_multigrid_solver({1e-8, 1000})), max_strain);
  const double mg_loose = max_strain_difference(
      problem, exact, solve_with(make_multigrid_solver({1e-5, 1000})), max_strain);
  const double original = max_strain_difference(
      problem, exact, solve_with(make_jacobi_pcg_solver({1e-5, 100000})), max_strain);
  std::printf(
      "max strain %.3g; relative strain error: multigrid 1e-8 %.2g, multigrid 1e-5 %.2g, "
      "original Jacobi PCG %.2g\n",
      max_strain, mg_default / max_strain, mg_loose / max_strain, original / max_strain);
  ASSERT_GT(max_strain, 0.0);
  EXPECT_LE(mg_default, 1e-6 * max_strain);
  EXPECT_LE(mg_loose, 1e-3 * max_strain);
}

}  // namespace
}  // namespace cellmatrix
