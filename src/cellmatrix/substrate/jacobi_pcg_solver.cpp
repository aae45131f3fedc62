// Jacobi-preconditioned conjugate gradients with the original code's stopping rule
// (model-spec §3): stop when rᵀD⁻¹r ≤ ψ·fᵀD⁻¹f (ψ = 1e-5 in ch. 2–3, 1e-6 in the FA code),
// warm-started from the previous solution. Kept to reproduce the original numbers; its
// squared-norm criterion leaves ~1 % error in the strains.
#include <chrono>
#include <cmath>
#include <vector>

#include "cellmatrix/core/preconditioned_cg.hpp"
#include "cellmatrix/substrate/linear_solver.hpp"

namespace cellmatrix {
namespace {

class JacobiPcgSolver final : public LinearSolver {
 public:
  explicit JacobiPcgSolver(const IterativeSolverParams& params) : params_(params) {}
  std::string_view name() const override { return "jacobi_pcg"; }

  void setup(const ElasticProblem& problem) override {
    problem_ = &problem;
    unit_ = unit_element_stiffness(problem.poisson_ratio);
    inverse_diagonal_ = stiffness_diagonal(problem, unit_);
    for (double& d : inverse_diagonal_) d = 1.0 / d;
    const std::size_t n = inverse_diagonal_.size();
    residual_.assign(n, 0.0);
    preconditioned_.assign(n, 0.0);
    direction_.assign(n, 0.0);
    product_.assign(n, 0.0);
  }

  SolveReport solve(std::span<const double> load, std::span<double> u) override {
    const auto start = std::chrono::steady_clock::now();
    const std::vector<std::uint8_t>& fixed = problem_->fixed;
    const std::size_t n = u.size();
    for (std::size_t d = 0; d < n; ++d) {
      if (fixed[d]) u[d] = 0.0;
    }
    apply_stiffness(*problem_, unit_, u, product_);
    load_norm_ = 0.0;
    for (std::size_t d = 0; d < n; ++d) {
      const double f = fixed[d] ? 0.0 : load[d];
      residual_[d] = fixed[d] ? 0.0 : f - product_[d];
      load_norm_ += f * inverse_diagonal_[d] * f;
    }
    solution_ = u;
    SolveReport report;
    report.iterations = preconditioned_cg(*this, params_.max_iterations).iterations;
    report.relative_residual = relative_residual(*problem_, load, u);
    report.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return report;
  }

 private:
  friend CgOutcome cellmatrix::preconditioned_cg<>(JacobiPcgSolver&, int);

  // The preconditioned_cg space (core/preconditioned_cg.hpp); the original's rule stops on
  // rᵀD⁻¹r ≤ ψ·fᵀD⁻¹f, tested on r·z.
  bool converged() const { return false; }
  void precondition() {
    for (std::size_t d = 0; d < residual_.size(); ++d) {
      preconditioned_[d] = inverse_diagonal_[d] * residual_[d];
    }
  }
  double residual_dot_preconditioned() const {
    double rz = 0.0;
    for (std::size_t d = 0; d < residual_.size(); ++d) rz += residual_[d] * preconditioned_[d];
    return rz;
  }
  bool converged_at(double rz) const { return !(rz > params_.tolerance * load_norm_); }
  double direction_and_apply(double beta, bool restart) {
    const std::size_t n = direction_.size();
    for (std::size_t d = 0; d < n; ++d) {
      direction_[d] = restart ? preconditioned_[d] : preconditioned_[d] + beta * direction_[d];
    }
    apply_stiffness(*problem_, unit_, direction_, product_);
    double pkp = 0.0;
    for (std::size_t d = 0; d < n; ++d) {
      if (problem_->fixed[d]) product_[d] = 0.0;
      pkp += direction_[d] * product_[d];
    }
    return pkp;
  }
  void step(double alpha) {
    for (std::size_t d = 0; d < direction_.size(); ++d) {
      solution_[d] += alpha * direction_[d];
      residual_[d] -= alpha * product_[d];
    }
  }
  bool restart_after_step() const { return false; }

  IterativeSolverParams params_;
  const ElasticProblem* problem_ = nullptr;
  ElementMatrix unit_{};
  std::vector<double> inverse_diagonal_, residual_, preconditioned_, direction_, product_;
  std::span<double> solution_;  // the displacement being solved for
  double load_norm_ = 0.0;      // fᵀD⁻¹f
};

}  // namespace

std::unique_ptr<LinearSolver> make_jacobi_pcg_solver(const IterativeSolverParams& params) {
  return std::make_unique<JacobiPcgSolver>(params);
}

double relative_residual(const ElasticProblem& problem, std::span<const double> load,
                         std::span<const double> displacement) {
  std::vector<double> product(displacement.size());
  apply_stiffness(problem, unit_element_stiffness(problem.poisson_ratio), displacement, product);
  double r2 = 0.0, f2 = 0.0;
  for (std::size_t d = 0; d < displacement.size(); ++d) {
    if (problem.fixed[d]) continue;
    const double r = load[d] - product[d];
    r2 += r * r;
    f2 += load[d] * load[d];
  }
  return f2 > 0 ? std::sqrt(r2 / f2) : std::sqrt(r2);
}

}  // namespace cellmatrix
