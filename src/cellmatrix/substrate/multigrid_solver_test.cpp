// Multigrid-preconditioned CG against an exact reference: a banded Cholesky solve of the
// assembled stiffness matrix (assemble_stiffness, an assembly independent of the solver's
// matrix-free operators).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <random>
#include <stdexcept>
#include <vector>

#include "cellmatrix/substrate/elastic_problem.hpp"
#include "cellmatrix/substrate/linear_solver.hpp"

namespace cellmatrix {
namespace {

using Modulus = std::function<double(int i, int j)>;  // Pa, per element

ElasticProblem make_problem(int nx, int ny, const Modulus& modulus) {
  ElasticProblem p;
  p.mesh = {nx, ny, 2.5e-6};
  p.youngs_modulus = ElementModuli(nx, ny, 0.0);
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) p.youngs_modulus.set(i, j, modulus(i, j));
  }
  p.poisson_ratio = 0.45;
  p.fixed = fixed_border(p.mesh);
  return p;
}

ElasticProblem uniform_problem(int nx, int ny) {
  return make_problem(nx, ny, [](int, int) { return 10e3; });
}

// Only the rigid-body modes pinned, as for the uniaxial stretch: both DOFs of the centre node
// and the y DOF of the node right of it.
void pin_rigid_modes(ElasticProblem& p) {
  std::fill(p.fixed.begin(), p.fixed.end(), 0);
  const int centre = p.mesh.node(p.mesh.nx / 2, p.mesh.ny / 2);
  p.fixed[2 * centre] = p.fixed[2 * centre + 1] = 1;
  p.fixed[2 * (centre + 1) + 1] = 1;
}

std::vector<double> random_loads(const ElasticProblem& p, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> force(-1e-6, 1e-6);  // N/m
  std::vector<double> f(static_cast<std::size_t>(p.mesh.dof_count()), 0.0);
  for (std::size_t d = 0; d < f.size(); ++d) {
    if (!p.fixed[d]) f[d] = force(rng);
  }
  return f;
}

// Loads of a free body: a uniaxial pull σ·Δx along y on the top and bottom borders (halved at
// the corners) plus random forces, made to balance (zero net force and torque over the free
// DOFs) by removing their rigid-mode components.
std::vector<double> balanced_loads(const ElasticProblem& p, unsigned seed) {
  const StructuredMesh& m = p.mesh;
  std::vector<double> f = random_loads(p, seed);
  for (double& v : f) v *= 1e-3;
  const double edge_force = 1000.0 * m.spacing_m;  // σ = 1 kPa
  for (int i = 0; i <= m.nx; ++i) {
    const double w = (i == 0 || i == m.nx) ? 0.5 : 1.0;
    f[2 * m.node(i, m.ny) + 1] += w * edge_force;
    f[2 * m.node(i, 0) + 1] -= w * edge_force;
  }
  // Gram–Schmidt against the translations and the rotation, restricted to the free DOFs.
  std::vector<std::vector<double>> modes(3, std::vector<double>(f.size(), 0.0));
  for (int j = 0; j <= m.ny; ++j) {
    for (int i = 0; i <= m.nx; ++i) {
      const int n = m.node(i, j);
      modes[0][2 * n] = 1.0;
      modes[1][2 * n + 1] = 1.0;
      modes[2][2 * n] = -(j - 0.5 * m.ny);
      modes[2][2 * n + 1] = i - 0.5 * m.nx;
    }
  }
  auto dot = [&](const std::vector<double>& a, const std::vector<double>& b) {
    double s = 0.0;
    for (std::size_t d = 0; d < a.size(); ++d) s += p.fixed[d] ? 0.0 : a[d] * b[d];
    return s;
  };
  for (std::size_t k = 0; k < modes.size(); ++k) {
    for (std::size_t l = 0; l < k; ++l) {
      const double c = dot(modes[k], modes[l]) / dot(modes[l], modes[l]);
      for (std::size_t d = 0; d < f.size(); ++d) modes[k][d] -= c * modes[l][d];
    }
  }
  for (const auto& mode : modes) {
    const double c = dot(f, mode) / dot(mode, mode);
    for (std::size_t d = 0; d < f.size(); ++d) f[d] -= c * mode[d];
  }
  for (std::size_t d = 0; d < f.size(); ++d) {
    if (p.fixed[d]) f[d] = 0.0;
  }
  return f;
}

// Exact solution by a banded Cholesky factorisation of the assembled K (DOFs numbered along the
// shorter side first to keep the band narrow).
std::vector<double> reference_solution(const ElasticProblem& p, const std::vector<double>& f) {
  const StructuredMesh& m = p.mesh;
  const CsrMatrix k = assemble_stiffness(p);
  const int n = k.rows;
  std::vector<int> order(static_cast<std::size_t>(n));
  for (int j = 0; j <= m.ny; ++j) {
    for (int i = 0; i <= m.nx; ++i) {
      const int position = m.nx <= m.ny ? i + j * (m.nx + 1) : j + i * (m.ny + 1);
      for (int c = 0; c < 2; ++c) order[2 * m.node(i, j) + c] = 2 * position + c;
    }
  }
  int band = 0;
  for (int r = 0; r < n; ++r) {
    for (int e = k.row_start[r]; e < k.row_start[r + 1]; ++e) {
      band = std::max(band, std::abs(order[r] - order[k.column[e]]));
    }
  }
  const std::size_t width = static_cast<std::size_t>(band) + 1;
  std::vector<double> l(static_cast<std::size_t>(n) * width, 0.0);  // row i: L(i, i − t)
  for (int r = 0; r < n; ++r) {
    for (int e = k.row_start[r]; e < k.row_start[r + 1]; ++e) {
      const int row = order[r], col = order[k.column[e]];
      if (col <= row) l[static_cast<std::size_t>(row) * width + (row - col)] = k.value[e];
    }
  }
  for (int i = 0; i < n; ++i) {
    const int first = std::max(0, i - band);
    for (int j = first; j <= i; ++j) {
      double sum = l[static_cast<std::size_t>(i) * width + (i - j)];
      for (int t = first; t < j; ++t) {
        sum -= l[static_cast<std::size_t>(i) * width + (i - t)] *
               l[static_cast<std::size_t>(j) * width + (j - t)];
      }
      if (i == j) {
        if (!(sum > 0.0)) throw std::runtime_error("reference: K not positive definite");
        l[static_cast<std::size_t>(i) * width] = std::sqrt(sum);
      } else {
        l[static_cast<std::size_t>(i) * width + (i - j)] =
            sum / l[static_cast<std::size_t>(j) * width];
      }
    }
  }
  std::vector<double> y(static_cast<std::size_t>(n));
  for (int d = 0; d < n; ++d) y[order[d]] = p.fixed[d] ? 0.0 : f[d];
  for (int i = 0; i < n; ++i) {
    for (int t = std::max(0, i - band); t < i; ++t) {
      y[i] -= l[static_cast<std::size_t>(i) * width + (i - t)] * y[t];
    }
    y[i] /= l[static_cast<std::size_t>(i) * width];
  }
  for (int i = n - 1; i >= 0; --i) {
    y[i] /= l[static_cast<std::size_t>(i) * width];
    for (int t = std::max(0, i - band); t < i; ++t) {
      y[t] -= l[static_cast<std::size_t>(i) * width + (i - t)] * y[i];
    }
  }
  std::vector<double> u(static_cast<std::size_t>(n));
  for (int d = 0; d < n; ++d) u[d] = y[order[d]];
  return u;
}

double relative_max_error(const std::vector<double>& u, const std::vector<double>& reference) {
  double error = 0.0, scale = 0.0;
  for (std::size_t d = 0; d < u.size(); ++d) {
    error = std::max(error, std::abs(u[d] - reference[d]));
    scale = std::max(scale, std::abs(reference[d]));
  }
  return error / scale;
}

struct Solved {
  std::vector<double> u;
  SolveReport report;
};

Solved solve_multigrid(const ElasticProblem& p, const std::vector<double>& f,
                       double tolerance = 1e-10) {
  auto solver = make_multigrid_solver({tolerance, 200});
  solver->setup(p);
  Solved s{std::vector<double>(f.size(), 0.0), {}};
  s.report = solver->solve(f, s.u);
  return s;
}

// Solves at tolerance 1e-10 and checks the solution and the reported residual.
void expect_matches_reference(const ElasticProblem& p, const std::vector<double>& f,
                              int max_iterations) {
  const Solved s = solve_multigrid(p, f);
  const std::vector<double> reference = reference_solution(p, f);
  EXPECT_LE(relative_max_error(s.u, reference), 1e-6);
  EXPECT_LE(s.report.relative_residual, 1e-10);
  EXPECT_NEAR(s.report.relative_residual, relative_residual(p, f, s.u), 1e-12);
  EXPECT_GT(s.report.iterations, 0);
  EXPECT_LE(s.report.iterations, max_iterations);
  EXPECT_GE(s.report.seconds, 0.0);
  for (std::size_t d = 0; d < s.u.size(); ++d) {
    if (p.fixed[d]) {
      ASSERT_EQ(s.u[d], 0.0) << "fixed DOF " << d;
    }
  }
}

TEST(MultigridSolver, Name) {
  EXPECT_EQ(make_multigrid_solver({})->name(), "multigrid");
}

// 37 × 29 (odd): two levels; 71 × 57: three levels with odd sizes on the first two.
TEST(MultigridSolver, UniformModulusOddSizesMatchesReference) {
  for (auto [nx, ny] : {std::pair{37, 29}, std::pair{71, 57}}) {
    SCOPED_TRACE(testing::Message() << nx << " x " << ny);
    const ElasticProblem p = uniform_problem(nx, ny);
    expect_matches_reference(p, random_loads(p, 1), 15);
  }
}

TEST(MultigridSolver, StiffnessGradientMatchesReference) {
  // model-spec §3: E(x) = max(1 Pa, 6000 Pa + 20 Pa/µm · x), x at the element centre.
  const ElasticProblem mild = make_problem(
      64, 30, [](int i, int) { return std::max(1.0, 6000.0 + 20.0 * 2.5 * (i + 0.5)); });
  expect_matches_reference(mild, random_loads(mild, 2), 15);
  // Steep, clamped at 1 Pa over the left sixth: four orders of magnitude across the mesh.
  const ElasticProblem steep =
      make_problem(61, 35, [](int i, int) { return std::max(1.0, 6000.0 + 250.0 * (i - 34)); });
  expect_matches_reference(steep, random_loads(steep, 3), 30);
}

TEST(MultigridSolver, ModulusJumpMatchesReference) {
  // E jumps 100× across a vertical line that is no coarse-grid line on the coarser levels.
  const ElasticProblem p = make_problem(71, 57, [](int i, int) { return i < 27 ? 1e3 : 1e5; });
  expect_matches_reference(p, random_loads(p, 4), 30);
}

TEST(MultigridSolver, ThreePinnedDofsFreeBorderMatchesReference) {
  // Free border, only the rigid modes pinned, balanced loads; 71 × 57 puts the centre pin
  // between coarse nodes, 72 × 56 on them.
  for (auto [nx, ny] : {std::pair{37, 29}, std::pair{71, 57}, std::pair{72, 56}}) {
    SCOPED_TRACE(testing::Message() << nx << " x " << ny);
    ElasticProblem p = uniform_problem(nx, ny);
    pin_rigid_modes(p);
    expect_matches_reference(p, balanced_loads(p, 5), 30);
  }
}

TEST(MultigridSolver, SmallAndThinMeshesMatchReference) {
  // Single-level problems (the coarsest solve alone) and strips in both orientations.
  for (auto [nx, ny] : {std::pair{3, 2}, std::pair{2, 7}, std::pair{400, 3}, std::pair{3, 300}}) {
    SCOPED_TRACE(testing::Message() << nx << " x " << ny);
    const ElasticProblem p = uniform_problem(nx, ny);
    expect_matches_reference(p, random_loads(p, 6), 60);
  }
  ElasticProblem pinned = uniform_problem(4, 3);
  pin_rigid_modes(pinned);
  expect_matches_reference(pinned, balanced_loads(pinned, 7), 5);
}

TEST(MultigridSolver, WarmStartFromTheSolutionStopsAtOnce) {
  const ElasticProblem p = make_problem(40, 33, [](int i, int) { return i < 20 ? 1e3 : 1e5; });
  const std::vector<double> f = random_loads(p, 8);
  auto solver = make_multigrid_solver({1e-10, 200});
  solver->setup(p);
  std::vector<double> u(f.size(), 0.0);
  const SolveReport first = solver->solve(f, u);
  EXPECT_GT(first.iterations, 1);
  const std::vector<double> solution = u;
  const SolveReport again = solver->solve(f, u);
  EXPECT_LE(again.iterations, 1);
  EXPECT_LE(again.relative_residual, 1e-10);
  EXPECT_LE(relative_max_error(u, solution), 1e-9);
}

// The V-cycle runs in float: loads far outside float's range (1e-38 … 3e38) must converge as
// well as ordinary ones, because the residual is scaled by a power of two before the cycle.
// (Beyond ~1e±150 the double norms themselves under- or overflow; no load comes near.)
TEST(MultigridSolver, LoadsOfAnyMagnitudeConvergeAlike) {
  const ElasticProblem p = make_problem(45, 38, [](int i, int) { return i < 20 ? 1e3 : 1e5; });
  const std::vector<double> f = random_loads(p, 10);
  const Solved reference = solve_multigrid(p, f);
  for (double scale : {1e-45, 1e-30, 1e30, 1e45}) {
    SCOPED_TRACE(testing::Message() << "loads × " << scale);
    std::vector<double> scaled = f;
    for (double& v : scaled) v *= scale;
    const Solved s = solve_multigrid(p, scaled);
    EXPECT_LE(s.report.relative_residual, 1e-10);
    // Scaling by a power of ten is not exact, so the iterates may differ by one iteration.
    EXPECT_LE(std::abs(s.report.iterations - reference.report.iterations), 1);
    std::vector<double> unscaled = s.u;
    for (double& v : unscaled) v /= scale;
    EXPECT_LE(relative_max_error(unscaled, reference.u), 1e-8);
  }
}

// Same inputs, the baseline and the AVX2 build of the kernels: the same bits (the guarantee
// that a run's outputs do not depend on the CPU it ran on).
TEST(MultigridSolver, Avx2KernelsAreBitIdenticalToBaseline) {
  if (!cpu_has_avx2()) GTEST_SKIP() << "this CPU or build has no AVX2 kernels";
  ElasticProblem pinned = uniform_problem(71, 57);
  pin_rigid_modes(pinned);
  ElasticProblem jump = make_problem(93, 61, [](int i, int) { return i < 27 ? 1e3 : 1e5; });
  for (const ElasticProblem* p : {&jump, &pinned}) {
    const std::vector<double> f0 = p == &pinned ? balanced_loads(*p, 11) : random_loads(*p, 11);
    const std::vector<double> f1 = p == &pinned ? balanced_loads(*p, 12) : random_loads(*p, 12);
    std::vector<double> u[2];
    SolveReport reports[2][2];
    const KernelChoice kernels[2] = {KernelChoice::baseline, KernelChoice::avx2};
    for (int k = 0; k < 2; ++k) {
      force_multigrid_kernels(kernels[k]);
      auto solver = make_multigrid_solver({1e-9, 200});
      solver->setup(*p);
      u[k].assign(f0.size(), 0.0);
      reports[k][0] = solver->solve(f0, u[k]);
      reports[k][1] = solver->solve(f1, u[k]);  // warm-started, as in a run
    }
    force_multigrid_kernels(KernelChoice::automatic);
    for (int s = 0; s < 2; ++s) {
      EXPECT_EQ(reports[0][s].iterations, reports[1][s].iterations);
      EXPECT_EQ(reports[0][s].relative_residual, reports[1][s].relative_residual);
    }
    ASSERT_EQ(u[0].size(), u[1].size());
    EXPECT_EQ(std::memcmp(u[0].data(), u[1].data(), u[0].size() * sizeof(double)), 0);
  }
}

// A solve warm-started from the displacement the previous solve returned reuses that solve's
// A x; one from a changed displacement must not. Either way the result is bit for bit that of
// a fresh solver given the same warm start.
TEST(MultigridSolver, ReusedProductGivesTheBitsOfAFreshSolve) {
  const ElasticProblem p = make_problem(45, 38, [](int i, int) { return i < 20 ? 1e3 : 1e5; });
  const std::vector<double> f0 = random_loads(p, 13), f1 = random_loads(p, 14);
  for (bool perturb : {false, true}) {
    SCOPED_TRACE(perturb ? "displacement changed between solves" : "displacement as returned");
    auto carried = make_multigrid_solver({1e-3, 200});
    carried->setup(p);
    std::vector<double> u(f0.size(), 0.0);
    carried->solve(f0, u);
    if (perturb) u[2 * p.mesh.node(20, 19)] *= 1.5;
    std::vector<double> fresh_u = u;
    const SolveReport with_carry = carried->solve(f1, u);
    auto fresh = make_multigrid_solver({1e-3, 200});
    fresh->setup(p);
    const SolveReport without = fresh->solve(f1, fresh_u);
    EXPECT_EQ(with_carry.iterations, without.iterations);
    EXPECT_EQ(with_carry.relative_residual, without.relative_residual);
    EXPECT_EQ(std::memcmp(u.data(), fresh_u.data(), u.size() * sizeof(double)), 0);
  }
}

TEST(MultigridSolver, IterationCountIndependentOfSize) {
  int iterations[2] = {0, 0};
  const int sizes[2] = {64, 256};
  for (int k = 0; k < 2; ++k) {
    const ElasticProblem p = uniform_problem(sizes[k], sizes[k]);
    const Solved s = solve_multigrid(p, random_loads(p, 9), 1e-8);
    EXPECT_LE(s.report.relative_residual, 1e-8);
    iterations[k] = s.report.iterations;
  }
  EXPECT_LE(iterations[1], 10);
  EXPECT_LE(std::abs(iterations[1] - iterations[0]), 2)
      << iterations[0] << " vs " << iterations[1] << " iterations";
}

TEST(MultigridSolver, ZeroLoadGivesZeroDisplacement) {
  const ElasticProblem p = uniform_problem(30, 20);
  auto solver = make_multigrid_solver({});
  solver->setup(p);
  std::vector<double> f(static_cast<std::size_t>(p.mesh.dof_count()), 0.0);
  for (std::size_t d = 0; d < f.size(); ++d) {
    if (p.fixed[d]) f[d] = 1.0;  // loads on fixed DOFs are ignored
  }
  std::vector<double> u(f.size(), 1e-6);  // a warm start that must not survive
  const SolveReport report = solver->solve(f, u);
  EXPECT_EQ(report.iterations, 0);
  EXPECT_EQ(report.relative_residual, 0.0);
  for (double v : u) ASSERT_EQ(v, 0.0);
}

TEST(MultigridSolver, IgnoresLoadsAndWarmStartAtFixedDofs) {
  const ElasticProblem p = uniform_problem(33, 27);
  std::vector<double> f = random_loads(p, 10);
  const std::vector<double> reference = reference_solution(p, f);
  std::vector<double> u(f.size(), 0.0);
  for (std::size_t d = 0; d < f.size(); ++d) {
    if (p.fixed[d]) {
      f[d] = 5e-6;
      u[d] = 1e-9;
    }
  }
  auto solver = make_multigrid_solver({1e-10, 200});
  solver->setup(p);
  solver->solve(f, u);
  EXPECT_LE(relative_max_error(u, reference), 1e-6);
  for (std::size_t d = 0; d < f.size(); ++d) {
    if (p.fixed[d]) {
      ASSERT_EQ(u[d], 0.0);
    }
  }
}

TEST(MultigridSolver, RepeatedSolvesWithOneSetup) {
  const ElasticProblem p = make_problem(45, 38, [](int i, int j) { return 2e3 + 40.0 * (i + j); });
  auto solver = make_multigrid_solver({1e-10, 200});
  solver->setup(p);
  for (unsigned seed : {11u, 12u}) {
    const std::vector<double> f = random_loads(p, seed);
    std::vector<double> u(f.size(), 0.0);
    solver->solve(f, u);
    EXPECT_LE(relative_max_error(u, reference_solution(p, f)), 1e-6) << "seed " << seed;
  }
}

TEST(MultigridSolver, StopsAtMaxIterations) {
  const ElasticProblem p = uniform_problem(40, 40);
  const std::vector<double> f = random_loads(p, 13);
  auto solver = make_multigrid_solver({1e-15, 2});
  solver->setup(p);
  std::vector<double> u(f.size(), 0.0);
  const SolveReport report = solver->solve(f, u);
  EXPECT_EQ(report.iterations, 2);
  EXPECT_GT(report.relative_residual, 1e-15);
  EXPECT_LT(report.relative_residual, 1e-2);
  EXPECT_NEAR(report.relative_residual, relative_residual(p, f, u), 1e-12);
}

TEST(MultigridSolver, RejectsInconsistentInput) {
  auto solver = make_multigrid_solver({});
  std::vector<double> f(8, 0.0), u(8, 0.0);
  EXPECT_THROW(solver->solve(f, u), std::logic_error);  // before setup
  ElasticProblem p = uniform_problem(5, 4);
  p.youngs_modulus = ElementModuli(5, 3, 10e3);  // one row short
  EXPECT_THROW(solver->setup(p), std::invalid_argument);
  p = uniform_problem(5, 4);
  p.youngs_modulus.set(2, 1,
                       0.0);  // an element without stiffness is fine while others hold its nodes
  solver->setup(p);
  std::vector<double> wrong(10, 0.0);
  EXPECT_THROW(solver->solve(wrong, wrong), std::invalid_argument);
}

}  // namespace
}  // namespace cellmatrix
