// A hyperelastic, strain-stiffening substrate (issue 17, item 2; thesis §2.4 discusses the
// strain stiffening of fibrous matrices and models it only as a *perceived* stiffness,
// eq. 2.9, on a linear substrate). Here the matrix itself stiffens: the displacement solves the
// nonlinear equilibrium f_int(u) = f by Newton iterations, in total-Lagrangian form on the same
// mesh (one bilinear element per site, 2×2 Gauss points, per unit thickness, loads taken in the
// reference configuration as the linear substrate takes them).
//
// Strain energy per unit reference area, with F = I + ∇u (2 × 2), J = det F, I₁ = tr FᵀF and
// the distortion measure Ī = I₁ − 2 − 2 ln J ≥ 0 (Ī ≈ 2 ε:ε at small strain):
//
//   W = g(Ī) + λ/2 (ln J)²,  μ = E/(2(1 + ν)),  λ = Eν/(1 − ν²)
//
//   neo_hookean             g = μ/2 Ī                    (compressible 2-D neo-Hookean)
//   power_stiffening        g = μ/2 Ī + μ/(3√2 ε_st) Ī^{3/2}
//   exponential_stiffening  g = μ/(2b) (e^{bĪ} − 1)     (Demiray 1972, J. Biomech. 5:309)
//
// λ is the plane-stress value, so every law linearises to exactly the linear substrate's
// D(E, ν) of eq. 2.6: the tangent at u = 0 is K (a test). The power law is eq. 2.9's stiffening
// made real: its distortional secant modulus is μ(1 + |ε|/ε_st) with |ε| = √(ε:ε) = √(Ī/2),
// i.e. a cell perceiving E(ε) = E₀(1 + ε/ε_st) perceives the material's own secant stiffness.
// The exponential law is the classic soft-tissue form; the fibrin and collagen gels of Storm et
// al. 2005 (Nature 435:191) stiffen about tenfold by 30–50 % shear. Both stiffen in distortion,
// not in area change (the (ln J)² term stays).
//
// Newton: the tangent K_T(u) is assembled element by element (8 × 8 each, kept for the
// iteration) and K_T δ = f − f_int(u) is solved by flexible CG preconditioned with the
// substrate's linear solver on the small-strain K (factorised or set up once: the existing
// direct or multigrid solver, unchanged); backtracking halves a step that does not lower the
// residual or inverts an element (J ≤ 0 at a Gauss point). Warm-started from the last MCS's
// displacement: the matrix is still undeformed again each MCS (the equilibrium is
// path-independent), the previous solution is only a start.
#pragma once

#include <array>
#include <span>
#include <string_view>
#include <vector>

#include "cellmatrix/core/tensor.hpp"
#include "cellmatrix/substrate/elastic_problem.hpp"
#include "cellmatrix/substrate/linear_solver.hpp"

namespace cellmatrix {

enum class StiffeningLaw { kNeoHookean, kPower, kExponential };

struct HyperelasticParams {
  StiffeningLaw law = StiffeningLaw::kNeoHookean;
  double stiffening_strain = 0.1;    // ε_st of the power law (eq. 2.9's 0.1)
  double stiffening_exponent = 5.0;  // b of the exponential law
  double tolerance = 1e-3;  // Newton: ‖f − f_int(u)‖₂ ≤ tolerance · ‖f‖₂ (free DOFs)
  int max_iterations = 30;  // Newton iterations per solve
};

// The law at one material point: first Piola–Kirchhoff stress P = ∂W/∂F and the tangent
// A = ∂²W/∂F∂F, F row-major (F₁₁, F₁₂, F₂₁, F₂₂). Throws nothing; `valid` is false for J ≤ 0.
struct PointResponse {
  bool valid = false;
  double energy = 0.0;
  std::array<double, 4> stress{};    // P
  std::array<double, 16> tangent{};  // A, row-major 4 × 4
};
// Without `with_tangent` the tangent is left at 0 (the line search needs only forces).
PointResponse point_response(const HyperelasticParams& params, double youngs_modulus,
                             double poisson_ratio, const std::array<double, 4>& deformation,
                             bool with_tangent = true);

// Element (i, j) of `mesh` at displacement `u`: internal force (8, element DOF order) and, if
// `tangent` is not null, tangent (8 × 8 row-major), per unit thickness. False if an element
// Gauss point has J ≤ 0.
bool element_response(const HyperelasticParams& params, const StructuredMesh& mesh,
                      double youngs_modulus, double poisson_ratio, std::span<const double> u, int i,
                      int j, double* force, double* tangent);

// Cauchy stress σ = P Fᵀ / J at the centre of element (i, j) (Pa).
SymTensor2 element_cauchy_stress(const HyperelasticParams& params, const StructuredMesh& mesh,
                                 double youngs_modulus, double poisson_ratio,
                                 std::span<const double> u, int i, int j);

struct NewtonReport {
  int newton_iterations = 0;
  int linear_iterations = 0;  // flexible-CG iterations, summed
  double relative_residual = 0.0;
  bool converged = false;
  bool inverted = false;                 // a step inverted an element and no shorter step helped
  std::vector<double> residual_history;  // the relative residual before each iteration, last
};

class HyperelasticSolver {
 public:
  explicit HyperelasticSolver(HyperelasticParams params) : params_(params) {}
  const HyperelasticParams& params() const { return params_; }

  // Solves f_int(u) = load for `problem` from the warm start in `displacement`, with
  // `preconditioner` set up on `problem` (its small-strain K).
  NewtonReport solve(const ElasticProblem& problem, LinearSolver& preconditioner,
                     std::span<const double> load, std::span<double> displacement);

  // The internal force f_int(u) over all DOFs (fixed DOFs: 0); false if an element is
  // inverted. Also fills the element tangents when `with_tangent`.
  bool internal_force(const ElasticProblem& problem, std::span<const double> u,
                      std::span<double> force, bool with_tangent);
  // y = K_T p with the tangents of the last internal_force(…, true); fixed DOFs: y = p.
  void apply_tangent(const ElasticProblem& problem, std::span<const double> p,
                     std::span<double> y) const;

  // Accumulated over all solves.
  long long total_newton_iterations() const { return total_newton_; }
  int max_newton_iterations() const { return max_newton_; }
  void set_counters(long long total_newton, int max_newton) {
    total_newton_ = total_newton;
    max_newton_ = max_newton;
  }

 private:
  // residual = load − force on the free DOFs (0 on fixed ones); returns its 2-norm.
  static double residual(const ElasticProblem& problem, std::span<const double> load,
                         std::span<const double> force, std::span<double> residual);
  int flexible_cg(const ElasticProblem& problem, LinearSolver& preconditioner,
                  std::span<const double> rhs, std::span<double> step, double tolerance);

  HyperelasticParams params_;
  std::vector<double> tangents_;  // 64 per element, row-major elements
  std::vector<double> force_, residual_, step_, trial_, r_, z_, p_, q_;
  long long total_newton_ = 0;
  int max_newton_ = 0;
};

std::string_view stiffening_law_name(StiffeningLaw law);

}  // namespace cellmatrix
