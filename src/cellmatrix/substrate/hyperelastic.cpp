#include "cellmatrix/substrate/hyperelastic.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "cellmatrix/core/preconditioned_cg.hpp"

namespace cellmatrix {

namespace {

// g(Ī), g′(Ī), g″(Ī) of the distortional energy (header).
struct Distortion {
  double value, first, second;
};

Distortion distortion(const HyperelasticParams& params, double mu, double ibar) {
  switch (params.law) {
    case StiffeningLaw::kPower: {
      const double c = mu / (3.0 * std::numbers::sqrt2 * params.stiffening_strain);
      const double root = std::sqrt(ibar);
      // g″ ~ Ī^{-1/2} is unbounded at Ī = 0, but it multiplies G ⊗ G ~ Ī: the product tends
      // to 0, which is what skipping it at Ī = 0 (G = 0 there) gives.
      return {0.5 * mu * ibar + c * ibar * root, 0.5 * mu + 1.5 * c * root,
              ibar > 0.0 ? 0.75 * c / root : 0.0};
    }
    case StiffeningLaw::kExponential: {
      const double b = params.stiffening_exponent;
      if (b == 0.0) return {0.5 * mu * ibar, 0.5 * mu, 0.0};
      const double e = std::exp(b * ibar);
      return {0.5 * mu / b * std::expm1(b * ibar), 0.5 * mu * e, 0.5 * mu * b * e};
    }
    case StiffeningLaw::kNeoHookean:
      break;
  }
  return {0.5 * mu * ibar, 0.5 * mu, 0.0};
}

// Shape-function gradients of the four corners at (ξ, η), in 1/m: dN_a/dX = ξ_a(1 + η_a η)/(2h),
// dN_a/dY = η_a(1 + ξ_a ξ)/(2h), corners counter-clockwise from (−1, −1).
struct CornerGradients {
  double dx[4], dy[4];
};

CornerGradients corner_gradients(double xi, double eta, double spacing) {
  static constexpr double kXi[4] = {-1, 1, 1, -1};
  static constexpr double kEta[4] = {-1, -1, 1, 1};
  CornerGradients g{};
  for (int a = 0; a < 4; ++a) {
    g.dx[a] = kXi[a] * (1.0 + kEta[a] * eta) / (2.0 * spacing);
    g.dy[a] = kEta[a] * (1.0 + kXi[a] * xi) / (2.0 * spacing);
  }
  return g;
}

// F = I + ∇u at a point from the element's local displacements (u0x, u0y, …, u3y).
std::array<double, 4> deformation_gradient(const double* local, const CornerGradients& g) {
  std::array<double, 4> f{1.0, 0.0, 0.0, 1.0};
  for (int a = 0; a < 4; ++a) {
    f[0] += local[2 * a] * g.dx[a];
    f[1] += local[2 * a] * g.dy[a];
    f[2] += local[2 * a + 1] * g.dx[a];
    f[3] += local[2 * a + 1] * g.dy[a];
  }
  return f;
}

void gather(const StructuredMesh& mesh, std::span<const double> u, int i, int j, double* local) {
  const auto dofs = mesh.element_dofs(i, j);
  for (int a = 0; a < 8; ++a) local[a] = u[dofs[a]];
}

double dot(std::span<const double> a, std::span<const double> b) {
  double sum = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) sum += a[k] * b[k];
  return sum;
}

}  // namespace

std::string_view stiffening_law_name(StiffeningLaw law) {
  switch (law) {
    case StiffeningLaw::kPower:
      return "power_stiffening";
    case StiffeningLaw::kExponential:
      return "exponential_stiffening";
    case StiffeningLaw::kNeoHookean:
      break;
  }
  return "neo_hookean";
}

PointResponse point_response(const HyperelasticParams& params, double youngs_modulus,
                             double poisson_ratio, const std::array<double, 4>& f,
                             bool with_tangent) {
  PointResponse out;
  const double j = f[0] * f[3] - f[1] * f[2];
  if (!(j > 0.0)) return out;
  out.valid = true;
  const double mu = youngs_modulus / (2.0 * (1.0 + poisson_ratio));
  // The plane-stress λ: the law linearises to eq. 2.6's D(E, ν).
  const double lambda = youngs_modulus * poisson_ratio / (1.0 - poisson_ratio * poisson_ratio);
  const std::array<double, 4> cof{f[3], -f[2], -f[1], f[0]};  // ∂J/∂F
  const double i1 = f[0] * f[0] + f[1] * f[1] + f[2] * f[2] + f[3] * f[3];
  const double log_j = std::log(j);
  const double ibar = std::max(0.0, i1 - 2.0 - 2.0 * log_j);  // ≥ 0 but for rounding
  const Distortion g = distortion(params, mu, ibar);
  const double h = 0.5 * lambda * log_j * log_j;
  const double h1 = lambda * log_j / j;
  const double h2 = lambda * (1.0 - log_j) / (j * j);
  out.energy = g.value + h;
  std::array<double, 4> grad{};  // G = ∂Ī/∂F = 2F − 2 cof F / J
  for (int a = 0; a < 4; ++a) {
    grad[a] = 2.0 * f[a] - 2.0 * cof[a] / j;
    out.stress[a] = g.first * grad[a] + h1 * cof[a];
  }
  if (!with_tangent) return out;
  // ∂cof/∂F: cof₁₁ = F₂₂, cof₁₂ = −F₂₁, cof₂₁ = −F₁₂, cof₂₂ = F₁₁.
  std::array<double, 16> dcof{};
  dcof[0 * 4 + 3] = 1.0;
  dcof[1 * 4 + 2] = -1.0;
  dcof[2 * 4 + 1] = -1.0;
  dcof[3 * 4 + 0] = 1.0;
  for (int a = 0; a < 4; ++a) {
    for (int b = 0; b < 4; ++b) {
      // ∂G/∂F = 2𝕀 − 2(∂cof/∂F / J − cof ⊗ cof / J²)
      const double dgrad =
          (a == b ? 2.0 : 0.0) - 2.0 * (dcof[a * 4 + b] / j - cof[a] * cof[b] / (j * j));
      out.tangent[a * 4 + b] = g.second * grad[a] * grad[b] + g.first * dgrad +
                               h2 * cof[a] * cof[b] + h1 * dcof[a * 4 + b];
    }
  }
  return out;
}

bool element_response(const HyperelasticParams& params, const StructuredMesh& mesh,
                      double youngs_modulus, double poisson_ratio, std::span<const double> u, int i,
                      int j, double* force, double* tangent) {
  double local[8];
  gather(mesh, u, i, j, local);
  std::fill(force, force + 8, 0.0);
  if (tangent != nullptr) std::fill(tangent, tangent + 64, 0.0);
  const double gauss = 1.0 / std::sqrt(3.0);
  const double weight = 0.25 * mesh.spacing_m * mesh.spacing_m;  // dA per Gauss point
  for (const double eta : {-gauss, gauss}) {
    for (const double xi : {-gauss, gauss}) {
      const CornerGradients g = corner_gradients(xi, eta, mesh.spacing_m);
      const PointResponse point =
          point_response(params, youngs_modulus, poisson_ratio, deformation_gradient(local, g),
                         tangent != nullptr);
      if (!point.valid) return false;
      if (tangent == nullptr) {
        for (int a = 0; a < 4; ++a) {
          for (int ci = 0; ci < 2; ++ci) {
            force[2 * a + ci] +=
                weight * (point.stress[2 * ci] * g.dx[a] + point.stress[2 * ci + 1] * g.dy[a]);
          }
        }
        continue;
      }
      // F index (i, J) → 2i + J; element DOF (a, i) → 2a + i; B_{(iJ),(a i)} = dN_a/dX_J, so
      // f_(a i) = Σ_J P_iJ dN_a/dX_J and K_(a i),(b k) = Σ_J dN_a/dX_J (A B)_(iJ),(b k).
      double ab[4][8];  // A B: row iJ, column (b k)
      for (int row = 0; row < 4; ++row) {
        const double* a_row = &point.tangent[row * 4];
        for (int b = 0; b < 4; ++b) {
          for (int ck = 0; ck < 2; ++ck) {
            ab[row][2 * b + ck] = a_row[2 * ck] * g.dx[b] + a_row[2 * ck + 1] * g.dy[b];
          }
        }
      }
      for (int a = 0; a < 4; ++a) {
        for (int ci = 0; ci < 2; ++ci) {
          const int r = 2 * a + ci;
          force[r] +=
              weight * (point.stress[2 * ci] * g.dx[a] + point.stress[2 * ci + 1] * g.dy[a]);
          const double* ab_x = ab[2 * ci];
          const double* ab_y = ab[2 * ci + 1];
          for (int c = 0; c < 8; ++c) {
            tangent[r * 8 + c] += weight * (g.dx[a] * ab_x[c] + g.dy[a] * ab_y[c]);
          }
        }
      }
    }
  }
  return true;
}

SymTensor2 element_cauchy_stress(const HyperelasticParams& params, const StructuredMesh& mesh,
                                 double youngs_modulus, double poisson_ratio,
                                 std::span<const double> u, int i, int j) {
  double local[8];
  gather(mesh, u, i, j, local);
  const std::array<double, 4> f =
      deformation_gradient(local, corner_gradients(0, 0, mesh.spacing_m));
  const PointResponse point = point_response(params, youngs_modulus, poisson_ratio, f);
  if (!point.valid) return {};
  const double det = f[0] * f[3] - f[1] * f[2];
  const std::array<double, 4>& p = point.stress;
  // σ = P Fᵀ / J (symmetric for an isotropic energy; the mean of the two shear entries).
  return {(p[0] * f[0] + p[1] * f[1]) / det, (p[2] * f[2] + p[3] * f[3]) / det,
          0.5 * ((p[0] * f[2] + p[1] * f[3]) + (p[2] * f[0] + p[3] * f[1])) / det};
}

bool HyperelasticSolver::internal_force(const ElasticProblem& problem, std::span<const double> u,
                                        std::span<double> force, bool with_tangent) {
  const StructuredMesh& mesh = problem.mesh;
  std::fill(force.begin(), force.end(), 0.0);
  if (with_tangent) tangents_.resize(static_cast<std::size_t>(mesh.element_count()) * 64);
  double element_force[8];
  for (int j = 0; j < mesh.ny; ++j) {
    for (int i = 0; i < mesh.nx; ++i) {
      double* tangent = with_tangent
                            ? tangents_.data() + (static_cast<std::size_t>(j) * mesh.nx + i) * 64
                            : nullptr;
      if (!element_response(params_, mesh, problem.youngs_modulus(i, j), problem.poisson_ratio, u,
                            i, j, element_force, tangent)) {
        return false;
      }
      const auto dofs = mesh.element_dofs(i, j);
      for (int a = 0; a < 8; ++a) force[dofs[a]] += element_force[a];
    }
  }
  for (std::size_t d = 0; d < force.size(); ++d) {
    if (problem.fixed[d]) force[d] = 0.0;
  }
  return true;
}

void HyperelasticSolver::apply_tangent(const ElasticProblem& problem, std::span<const double> p,
                                       std::span<double> y) const {
  const int nx = problem.mesh.nx;
  apply_element_matrices(problem, p, y, [&](int i, int j, const double* local, double* out) {
    const double* k = tangents_.data() + (static_cast<std::size_t>(j) * nx + i) * 64;
    for (int r = 0; r < 8; ++r) {
      double sum = 0.0;
      for (int c = 0; c < 8; ++c) sum += k[r * 8 + c] * local[c];
      out[r] = sum;
    }
  });
}

double HyperelasticSolver::residual(const ElasticProblem& problem, std::span<const double> load,
                                    std::span<const double> force, std::span<double> residual) {
  double sum = 0.0;
  for (std::size_t d = 0; d < load.size(); ++d) {
    if (problem.fixed[d]) {
      residual[d] = 0.0;
      continue;
    }
    const double r = load[d] - force[d];
    residual[d] = r;
    sum += r * r;
  }
  return std::sqrt(sum);
}

// The Newton step's space for preconditioned_cg (core/preconditioned_cg.hpp): K_T δ = rhs from
// δ = 0, stopped at ‖r‖ ≤ tolerance·‖rhs‖, with the flexible CG's β (Notay 2000, the
// Polak–Ribière form): the preconditioner is an inexact solve (multigrid to its tolerance), so
// it differs slightly from one application to the next.
namespace {

struct FlexibleCgSpace {
  const HyperelasticSolver& solver;
  const ElasticProblem& problem;
  LinearSolver& preconditioner;
  std::span<double> delta;  // the Newton step being solved for
  std::vector<double>& r;
  std::vector<double>& z;
  std::vector<double>& p;
  std::vector<double>& q;
  double target = 0.0;
  double alpha = 0.0;  // of the last step, for β

  bool converged() const { return std::sqrt(dot(r, r)) <= target; }
  void precondition() {
    std::fill(z.begin(), z.end(), 0.0);
    preconditioner.solve(r, z);
    for (std::size_t d = 0; d < z.size(); ++d) {
      if (problem.fixed[d]) z[d] = 0.0;
    }
  }
  double residual_dot_preconditioned() const { return dot(z, r); }
  bool converged_at(double) const { return false; }
  double beta_numerator(double) const { return -alpha * dot(z, q); }  // z·(r_new − r_old)
  double direction_and_apply(double beta, bool restart) {
    for (std::size_t d = 0; d < p.size(); ++d) p[d] = restart ? z[d] : z[d] + beta * p[d];
    solver.apply_tangent(problem, p, q);  // p and so q are 0 at fixed DOFs
    return dot(p, q);
  }
  void step(double a) {
    alpha = a;
    for (std::size_t d = 0; d < p.size(); ++d) {
      delta[d] += a * p[d];
      r[d] -= a * q[d];
    }
  }
  bool restart_after_step() const { return false; }
};

}  // namespace

int HyperelasticSolver::flexible_cg(const ElasticProblem& problem, LinearSolver& preconditioner,
                                    std::span<const double> rhs, std::span<double> step,
                                    double tolerance) {
  const std::size_t n = rhs.size();
  r_.assign(rhs.begin(), rhs.end());
  z_.assign(n, 0.0);
  p_.resize(n);
  q_.resize(n);
  std::fill(step.begin(), step.end(), 0.0);
  FlexibleCgSpace space{*this, problem, preconditioner, step, r_, z_, p_, q_};
  space.target = tolerance * std::sqrt(dot(r_, r_));
  constexpr int kMaxIterations = 500;
  return preconditioned_cg(space, kMaxIterations).iterations;
}

NewtonReport HyperelasticSolver::solve(const ElasticProblem& problem, LinearSolver& preconditioner,
                                       std::span<const double> load,
                                       std::span<double> displacement) {
  const std::size_t n = load.size();
  NewtonReport report;
  force_.resize(n);
  residual_.resize(n);
  step_.resize(n);
  trial_.resize(n);
  double load_norm = 0.0;
  for (std::size_t d = 0; d < n; ++d) {
    if (problem.fixed[d]) {
      displacement[d] = 0.0;
    } else {
      load_norm += load[d] * load[d];
    }
  }
  load_norm = std::sqrt(load_norm);
  if (load_norm == 0.0) {  // the unloaded matrix is undeformed
    std::fill(displacement.begin(), displacement.end(), 0.0);
    report.converged = true;
    return report;
  }
  if (!internal_force(problem, displacement, force_, true)) {
    std::fill(displacement.begin(), displacement.end(), 0.0);  // an unusable warm start
    internal_force(problem, displacement, force_, true);
  }
  double residual_2norm = residual(problem, load, force_, residual_);
  for (;;) {
    report.relative_residual = residual_2norm / load_norm;
    report.residual_history.push_back(report.relative_residual);
    if (report.relative_residual <= params_.tolerance) {
      report.converged = true;
      break;
    }
    if (report.newton_iterations == params_.max_iterations) break;
    // Inexact Newton: the linear step to 1e-2 of the residual, tighter as it converges.
    const double forcing = std::clamp(report.relative_residual, 1e-4, 1e-2);
    report.linear_iterations += flexible_cg(problem, preconditioner, residual_, step_, forcing);
    ++report.newton_iterations;
    bool accepted = false;
    bool inverted = false;
    for (double t = 1.0; t >= 1.0 / 4096; t *= 0.5) {
      for (std::size_t d = 0; d < n; ++d) trial_[d] = displacement[d] + t * step_[d];
      if (!internal_force(problem, trial_, force_, false)) {
        inverted = true;
        continue;
      }
      // residual_ holds the trial's residual: the accepted one is the next step's right side.
      const double trial_residual = residual(problem, load, force_, residual_);
      if (trial_residual < (1.0 - 1e-4 * t) * residual_2norm) {
        std::copy(trial_.begin(), trial_.end(), displacement.begin());
        residual_2norm = trial_residual;
        accepted = true;
        // The tangent only if another iteration follows.
        if (residual_2norm / load_norm > params_.tolerance &&
            report.newton_iterations < params_.max_iterations) {
          internal_force(problem, displacement, force_, true);
        }
        break;
      }
    }
    if (!accepted) {
      report.inverted = inverted;
      internal_force(problem, displacement, force_, false);  // the last accepted state
      break;
    }
  }
  total_newton_ += report.newton_iterations;
  max_newton_ = std::max(max_newton_, report.newton_iterations);
  return report;
}

}  // namespace cellmatrix
