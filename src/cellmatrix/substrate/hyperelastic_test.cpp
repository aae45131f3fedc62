// The hyperelastic substrate (hyperelastic.hpp): the law's stress and tangent against finite
// differences, the tangent at rest equal to the linear K (every law linearises to eq. 2.6),
// a homogeneous large stretch against the analytic solution of the 2-D law, small-strain
// agreement with the linear substrate, Newton's convergence, and the substrate's fields.
#include "cellmatrix/substrate/hyperelastic.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "cellmatrix/substrate/boundary_conditions.hpp"
#include "cellmatrix/substrate/solver_registry.hpp"
#include "cellmatrix/substrate/substrate.hpp"
#include "cellmatrix/substrate/testing.hpp"

namespace cellmatrix {
namespace {

constexpr double kModulus = 10000.0;  // Pa
constexpr double kNu = 0.45;

std::vector<HyperelasticParams> every_law() {
  HyperelasticParams neo;
  HyperelasticParams power;
  power.law = StiffeningLaw::kPower;
  HyperelasticParams exponential;
  exponential.law = StiffeningLaw::kExponential;
  return {neo, power, exponential};
}

// Central differences of the energy (stress) and of the stress (tangent) at a strain of ≈ 20 %:
// the step 1e-6 leaves a truncation error ≈ 1e-12 and a rounding error ≈ 1e-16/1e-6 relative,
// so 1e-6 of the largest entry separates a right derivative from a wrong one by far.
TEST(Hyperelastic, StressAndTangentAreTheDerivativesOfTheEnergy) {
  const std::array<double, 4> f{1.2, 0.1, -0.05, 0.9};
  for (const HyperelasticParams& params : every_law()) {
    const PointResponse at = point_response(params, kModulus, kNu, f);
    ASSERT_TRUE(at.valid);
    const double h = 1e-6;
    double largest_stress = 0.0, largest_tangent = 0.0;
    for (int a = 0; a < 4; ++a) largest_stress = std::max(largest_stress, std::abs(at.stress[a]));
    for (double v : at.tangent) largest_tangent = std::max(largest_tangent, std::abs(v));
    for (int a = 0; a < 4; ++a) {
      std::array<double, 4> up = f, down = f;
      up[a] += h;
      down[a] -= h;
      const PointResponse p = point_response(params, kModulus, kNu, up);
      const PointResponse m = point_response(params, kModulus, kNu, down);
      EXPECT_NEAR((p.energy - m.energy) / (2 * h), at.stress[a], 1e-6 * largest_stress)
          << stiffening_law_name(params.law) << " P" << a;
      for (int b = 0; b < 4; ++b) {
        EXPECT_NEAR((p.stress[b] - m.stress[b]) / (2 * h), at.tangent[b * 4 + a],
                    1e-6 * largest_tangent)
            << stiffening_law_name(params.law) << " A" << b << a;
      }
    }
    EXPECT_FALSE(point_response(params, kModulus, kNu, {1.0, 0.0, 0.0, -0.1}).valid);
  }
}

// At rest every law is the linear plane-stress material: the element tangent is E · K_e(ν)
// (eq. 2.4–2.6) to rounding, and the stress is 0.
TEST(Hyperelastic, TangentAtRestIsTheLinearElementStiffness) {
  const StructuredMesh mesh{3, 3, 2.5e-6};
  const std::vector<double> u(static_cast<std::size_t>(mesh.dof_count()), 0.0);
  const ElementMatrix linear = unit_element_stiffness(kNu);
  for (const HyperelasticParams& params : every_law()) {
    double force[8], tangent[64];
    ASSERT_TRUE(element_response(params, mesh, kModulus, kNu, u, 1, 1, force, tangent));
    for (int a = 0; a < 8; ++a) EXPECT_EQ(force[a], 0.0);
    for (int k = 0; k < 64; ++k) {
      EXPECT_NEAR(tangent[k], kModulus * linear[k], 1e-12 * kModulus) << k;
    }
  }
}

// The element tangent is the derivative of the element force, at a random displacement with
// strains up to ≈ 15 % (the same error argument as above).
TEST(Hyperelastic, ElementTangentIsTheDerivativeOfTheElementForce) {
  const StructuredMesh mesh{2, 2, 2.5e-6};
  std::vector<double> u(static_cast<std::size_t>(mesh.dof_count()));
  for (std::size_t d = 0; d < u.size(); ++d) {
    u[d] = 0.15 * mesh.spacing_m * std::sin(1.7 * static_cast<double>(d) + 0.3);
  }
  const auto dofs = mesh.element_dofs(1, 0);
  for (const HyperelasticParams& params : every_law()) {
    double force[8], tangent[64];
    ASSERT_TRUE(element_response(params, mesh, kModulus, kNu, u, 1, 0, force, tangent));
    double largest = 0.0;
    for (double v : tangent) largest = std::max(largest, std::abs(v));
    // The force-only evaluation (the line search's) gives the same bits.
    double force_only[8];
    ASSERT_TRUE(element_response(params, mesh, kModulus, kNu, u, 1, 0, force_only, nullptr));
    for (int a = 0; a < 8; ++a) EXPECT_EQ(force_only[a], force[a]);
    const double h = 1e-6 * mesh.spacing_m;
    for (int b = 0; b < 8; ++b) {
      std::vector<double> up = u, down = u;
      up[dofs[b]] += h;
      down[dofs[b]] -= h;
      double fp[8], fm[8];
      ASSERT_TRUE(element_response(params, mesh, kModulus, kNu, up, 1, 0, fp, nullptr));
      ASSERT_TRUE(element_response(params, mesh, kModulus, kNu, down, 1, 0, fm, nullptr));
      for (int a = 0; a < 8; ++a) {
        EXPECT_NEAR((fp[a] - fm[a]) / (2 * h), tangent[a * 8 + b], 1e-6 * largest)
            << stiffening_law_name(params.law) << " K" << a << b;
      }
    }
  }
}

// The homogeneous solution of a free plate under a nominal (dead-load) stress s along y:
// F = diag(a, b) with P₁₁ = 0 and P₂₂ = s, from the textbook form of the law,
// P = 2g′(Ī)(F − F⁻ᵀ) + λ ln J F⁻ᵀ, solved here by a 2-D Newton on finite differences.
struct Homogeneous {
  double a = 1.0, b = 1.0;
};

Homogeneous homogeneous_stretch(const HyperelasticParams& params, double s) {
  const double mu = kModulus / (2 * (1 + kNu));
  const double lambda = kModulus * kNu / (1 - kNu * kNu);
  auto piola = [&](double a, double b) {
    const double ibar = a * a + b * b - 2 - 2 * std::log(a * b);
    double g1 = 0.5 * mu;
    if (params.law == StiffeningLaw::kPower) {
      g1 += 1.5 * mu / (3 * std::numbers::sqrt2 * params.stiffening_strain) * std::sqrt(ibar);
    } else if (params.law == StiffeningLaw::kExponential) {
      g1 *= std::exp(params.stiffening_exponent * ibar);
    }
    const double log_j = std::log(a * b);
    return std::array<double, 2>{2 * g1 * (a - 1 / a) + lambda * log_j / a,
                                 2 * g1 * (b - 1 / b) + lambda * log_j / b - s};
  };
  Homogeneous x;
  for (int it = 0; it < 100; ++it) {
    const auto r = piola(x.a, x.b);
    const double h = 1e-7;
    const auto ra = piola(x.a + h, x.b), rb = piola(x.a, x.b + h);
    const double j11 = (ra[0] - r[0]) / h, j21 = (ra[1] - r[1]) / h;
    const double j12 = (rb[0] - r[0]) / h, j22 = (rb[1] - r[1]) / h;
    const double det = j11 * j22 - j12 * j21;
    x.a -= (j22 * r[0] - j12 * r[1]) / det;
    x.b -= (-j21 * r[0] + j11 * r[1]) / det;
  }
  return x;
}

// A free 12 × 10 plate under s = 2000 Pa along y (a linear strain of 0.2): bilinear elements
// represent the homogeneous deformation exactly and the edge loads are consistent, so the FE
// solution is the analytic one to the Newton tolerance (1e-10 here; the bar 1e-7 of the strain).
// The stiffening laws stretch less than the neo-Hookean one, which stretches more than linear
// theory (its nominal stress softens in tension).
TEST(Hyperelastic, LargeHomogeneousStretchMatchesTheAnalyticSolution) {
  const double s = 2000.0;
  double neo_strain = 0.0;
  for (HyperelasticParams params : every_law()) {
    params.tolerance = 1e-10;
    StretchedPlate plate(12, 10, kModulus, kNu, s);
    plate.substrate->set_hyperelasticity(params);
    plate.fields.read<SymTensor2>("stress");
    plate.solve();
    const Homogeneous exact = homogeneous_stretch(params, s);
    const SymTensor2 strain = plate.fields.get<SymTensor2>("strain_tensor").at(6, 5);
    EXPECT_NEAR(strain.yy, exact.b - 1, 1e-7) << stiffening_law_name(params.law);
    EXPECT_NEAR(strain.xx, exact.a - 1, 1e-7) << stiffening_law_name(params.law);
    EXPECT_NEAR(strain.xy, 0.0, 1e-9);
    // Cauchy stress of the dead load: σ_yy = P₂₂ F₂₂ / J = s / a, σ_xx = 0.
    const SymTensor2 stress = plate.fields.get<SymTensor2>("stress").at(6, 5);
    EXPECT_NEAR(stress.yy, s / exact.a, 1e-5 * s);
    EXPECT_NEAR(stress.xx, 0.0, 1e-5 * s);
    if (params.law == StiffeningLaw::kNeoHookean) {
      neo_strain = strain.yy;
      EXPECT_GT(strain.yy, s / kModulus);
    } else {
      EXPECT_LT(strain.yy, 0.8 * neo_strain) << stiffening_law_name(params.law);
    }
  }
}

// A fixed-border 24 × 24 substrate pulled by four inward point forces (a contracting cell).
struct PulledSquare {
  explicit PulledSquare(double force_n_per_m) {
    problem.mesh = {24, 24, 2.5e-6};
    problem.poisson_ratio = kNu;
    problem.youngs_modulus = ElementModuli(24, 24, kModulus);
    problem.fixed = fixed_border(problem.mesh);
    load.assign(static_cast<std::size_t>(problem.mesh.dof_count()), 0.0);
    load[2 * problem.mesh.node(8, 12)] = force_n_per_m;
    load[2 * problem.mesh.node(16, 12)] = -force_n_per_m;
    load[2 * problem.mesh.node(12, 8) + 1] = force_n_per_m;
    load[2 * problem.mesh.node(12, 16) + 1] = -force_n_per_m;
  }
  std::vector<double> linear_solution() const {
    std::vector<double> u(load.size(), 0.0);
    auto solver = find_solver("direct")->make({});
    solver->setup(problem);
    solver->solve(load, u);
    return u;
  }
  ElasticProblem problem;
  std::vector<double> load;
};

// Small strain: the hyperelastic solution tends to the linear one. The difference (strain
// error relative to the largest strain) is the first nonlinear term, O(ε) relative: the
// geometric terms give ≈ 0.7 ε here, the power law's stiffening ≈ 12 ε (its |ε|/ε_st with
// ε_st = 0.1). A 1e-6 N/m point force gives strains ≈ 1e-5, where the difference must be below
// 20 ε; ten times the force must give 3–30 times the relative difference (O(ε) scaling: 10).
TEST(Hyperelastic, SmallStrainsAgreeWithTheLinearSubstrate) {
  for (HyperelasticParams params : every_law()) {
    params.tolerance = 1e-10;
    double previous = 0.0;
    for (const double force : {1e-6, 1e-5}) {
      PulledSquare square(force);
      const std::vector<double> linear = square.linear_solution();
      auto preconditioner = find_solver("direct")->make({});
      preconditioner->setup(square.problem);
      HyperelasticSolver newton(params);
      std::vector<double> u(square.load.size(), 0.0);
      const NewtonReport report = newton.solve(square.problem, *preconditioner, square.load, u);
      ASSERT_TRUE(report.converged);
      const StrainDifference diff = strain_difference(square.problem.mesh, linear, u);
      if (force == 1e-6) {
        EXPECT_LT(diff.max_strain, 2e-5);
        EXPECT_LT(diff.relative(), 20 * diff.max_strain) << stiffening_law_name(params.law);
      } else {
        const double growth = diff.relative() / previous;
        EXPECT_GT(growth, 3.0) << stiffening_law_name(params.law);
        EXPECT_LT(growth, 30.0) << stiffening_law_name(params.law);
      }
      previous = diff.relative();
    }
  }
}

// Newton converges quadratically: from rest, to strains of ≈ 10 % under the point forces,
// the relative residual reaches 1e-10 within 8 iterations and its last steps fall faster than
// linearly (each ratio r_{k+1}/r_k below 0.1 once r_k < 1e-2); a fixed-tangent iteration
// would take dozens. The multigrid preconditioner (inexact, flexible CG) converges to the same
// displacement (strain difference below 1e-6 of the largest strain).
TEST(Hyperelastic, NewtonConvergesFastWithEitherPreconditioner) {
  for (HyperelasticParams params : every_law()) {
    params.tolerance = 1e-10;
    PulledSquare square(0.02);  // a largest linear strain of ≈ 0.19
    std::vector<double> solutions[2];
    const char* names[2] = {"direct", "multigrid"};
    for (int s = 0; s < 2; ++s) {
      auto preconditioner = find_solver(names[s])->make({1e-3, 10000});
      preconditioner->setup(square.problem);
      HyperelasticSolver newton(params);
      solutions[s].assign(square.load.size(), 0.0);
      const NewtonReport report =
          newton.solve(square.problem, *preconditioner, square.load, solutions[s]);
      ASSERT_TRUE(report.converged) << names[s] << " " << stiffening_law_name(params.law);
      EXPECT_LE(report.newton_iterations, 8) << names[s] << " " << stiffening_law_name(params.law);
      const auto& history = report.residual_history;
      for (std::size_t k = 1; k < history.size(); ++k) {
        if (history[k - 1] < 1e-2) {
          EXPECT_LT(history[k] / history[k - 1], 0.1) << k;
        }
      }
    }
    const StrainDifference largest = strain_difference(square.problem.mesh, solutions[0],
                                                       std::vector<double>(square.load.size()));
    EXPECT_GT(largest.max_strain, 0.05) << stiffening_law_name(params.law);
    EXPECT_LT(strain_difference(square.problem.mesh, solutions[0], solutions[1]).relative(), 1e-6);
  }
}

// No load: the matrix is undeformed, whatever the warm start.
TEST(Hyperelastic, NoLoadIsNoDisplacement) {
  StretchedPlate plate(6, 6, kModulus, kNu, 0.0);
  plate.substrate->set_hyperelasticity({});
  plate.solve();
  for (double u : plate.substrate->displacement()) EXPECT_EQ(u, 0.0);
}

// Forces no matrix of this stiffness can carry: a clear SolveFailed, not a wrong result.
TEST(Hyperelastic, ForcesBeyondTheMaterialAreAnError) {
  PulledSquare square(60.0);  // a linear strain of ≈ 15: the elements would turn inside out
  FieldRegistry fields;
  const Lattice lattice(24, 24, Boundary::kWall, Boundary::kWall, 2);
  Substrate substrate(square.problem, find_solver("direct")->make({}),
                      add_substrate_fields(fields, LatticeGeometry(lattice)),
                      std::vector<double>(square.load.size(), 0.0));
  substrate.set_hyperelasticity({});
  substrate.cell_load() = square.load;
  EXPECT_THROW(substrate.solve(), SolveFailed);
}

// With memory the hyperelastic substrate is not built: refused either way round.
TEST(Hyperelastic, MemoryIsRefused) {
  StretchedPlate plate(6, 6, kModulus, kNu, 10.0);
  plate.substrate->set_hyperelasticity({});
  EXPECT_THROW(plate.substrate->set_viscoelasticity({Rheology::kZener, 10.0, 1.0, 1.0}),
               std::logic_error);
  StretchedPlate other(6, 6, kModulus, kNu, 10.0);
  other.substrate->set_viscoelasticity({Rheology::kZener, 10.0, 1.0, 1.0});
  EXPECT_THROW(other.substrate->set_hyperelasticity({}), std::logic_error);
}

}  // namespace
}  // namespace cellmatrix
