// preconditioned_cg on a small SPD system with a known solution: the 1D Dirichlet Laplacian
// plus a varying diagonal, Jacobi-preconditioned, stopped on ‖r‖₂ ≤ tol·‖b‖₂.
#include "cellmatrix/core/preconditioned_cg.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace cellmatrix {
namespace {

class LaplacianSpace {
 public:
  LaplacianSpace(std::size_t n, double tolerance)
      : n_(n), x_(n, 0.0), exact_(n), b_(n), r_(n), z_(n), p_(n, 0.0), q_(n) {
    for (std::size_t i = 0; i < n; ++i) exact_[i] = std::sin(0.1 * static_cast<double>(i)) + 1.0;
    apply(exact_, b_);
    r_ = b_;  // x = 0
    double b2 = 0.0;
    for (double v : b_) b2 += v * v;
    limit_ = tolerance * std::sqrt(b2);
  }

  bool converged() const { return !(norm(r_) > limit_); }
  void precondition() {
    for (std::size_t i = 0; i < n_; ++i) z_[i] = r_[i] / diagonal(i);
  }
  double residual_dot_preconditioned() const { return dot(r_, z_); }
  bool converged_at(double) const { return false; }
  double direction_and_apply(double beta, bool restart) {
    for (std::size_t i = 0; i < n_; ++i) p_[i] = restart ? z_[i] : z_[i] + beta * p_[i];
    apply(p_, q_);
    return dot(p_, q_);
  }
  void step(double alpha) {
    for (std::size_t i = 0; i < n_; ++i) {
      x_[i] += alpha * p_[i];
      r_[i] -= alpha * q_[i];
    }
  }
  bool restart_after_step() const { return false; }

  double max_error() const {
    double e = 0.0;
    for (std::size_t i = 0; i < n_; ++i) e = std::max(e, std::abs(x_[i] - exact_[i]));
    return e;
  }
  double true_relative_residual() const {
    std::vector<double> ax(n_);
    apply(x_, ax);
    double r2 = 0.0, b2 = 0.0;
    for (std::size_t i = 0; i < n_; ++i) {
      r2 += (b_[i] - ax[i]) * (b_[i] - ax[i]);
      b2 += b_[i] * b_[i];
    }
    return std::sqrt(r2 / b2);
  }

 private:
  double diagonal(std::size_t i) const { return 2.0 + 0.5 * static_cast<double>(i % 7); }
  void apply(const std::vector<double>& u, std::vector<double>& out) const {
    for (std::size_t i = 0; i < n_; ++i) {
      out[i] = diagonal(i) * u[i] - (i > 0 ? u[i - 1] : 0.0) - (i + 1 < n_ ? u[i + 1] : 0.0);
    }
  }
  static double dot(const std::vector<double>& a, const std::vector<double>& b) {
    double s = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
    return s;
  }
  static double norm(const std::vector<double>& a) { return std::sqrt(dot(a, a)); }

  std::size_t n_;
  std::vector<double> x_, exact_, b_, r_, z_, p_, q_;
  double limit_ = 0.0;
};

// Exact arithmetic ends CG in at most n iterations; the matrix is diagonally dominant
// (condition number < 10), so 1e-12 is reached in far fewer, with the error of the solution
// bounded by cond · relative residual.
TEST(PreconditionedCg, SolvesAnSpdSystemToTheTolerance) {
  LaplacianSpace space(200, 1e-12);
  const CgOutcome outcome = preconditioned_cg(space, 1000);
  EXPECT_FALSE(outcome.reached_limit);
  EXPECT_FALSE(outcome.broke_down);
  EXPECT_GT(outcome.iterations, 5);
  EXPECT_LT(outcome.iterations, 100);
  EXPECT_LE(space.true_relative_residual(), 1e-11);
  EXPECT_LT(space.max_error(), 1e-10);
}

TEST(PreconditionedCg, StopsAtTheIterationLimitAndSaysSo) {
  LaplacianSpace space(200, 1e-12);
  const CgOutcome outcome = preconditioned_cg(space, 3);
  EXPECT_TRUE(outcome.reached_limit);
  EXPECT_EQ(outcome.iterations, 3);
  EXPECT_GT(space.true_relative_residual(), 1e-6);
}

}  // namespace
}  // namespace cellmatrix
