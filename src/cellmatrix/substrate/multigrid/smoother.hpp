// The Chebyshev smoother of the V-cycle and the estimate of its interval.
// Part of the multigrid solver (multigrid_solver.cpp has the overview). Header-only: the
// solver is one translation unit, so the kernels stay inlinable into the CG and V-cycle loops.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "cellmatrix/substrate/multigrid/operators.hpp"

namespace cellmatrix::multigrid {

// d ← α·previous + β·D⁻¹(b − Au) along a node row (Au in `applied`). Separate kernels for
// previous = d and previous ≠ d, so that every pointer can be restrict (the loops vectorise).
template <class Real>
void chebyshev_row(int n, Real alpha, Real beta, const Real* __restrict previous,
                   const Real* __restrict inv, const Real* __restrict b,
                   const Real* __restrict applied, Real* __restrict d) {
  for (int i = 0; i < n; ++i) d[i] = alpha * previous[i] + beta * inv[i] * (b[i] - applied[i]);
}
template <class Real>
void chebyshev_row_in_place(int n, Real alpha, Real beta, const Real* __restrict inv,
                            const Real* __restrict b, const Real* __restrict applied,
                            Real* __restrict d) {
  for (int i = 0; i < n; ++i) d[i] = alpha * d[i] + beta * inv[i] * (b[i] - applied[i]);
}

// One Chebyshev step: d ← α·d' + β·D⁻¹(b − A x), then x ← x + d, where d' (`previous`) is
// level.d or, right after a zero start, x itself. x is updated one node row behind, once no
// later row needs its old values.
template <class Real>
void chebyshev_step(LevelT<Real>& level, const Real* b, Real* x, const Real* previous,
                    double alpha_coefficient, double beta_coefficient) {
  const Real alpha = static_cast<Real>(alpha_coefficient);
  const Real beta = static_cast<Real>(beta_coefficient);
  with_operator(level, [&](auto& op) {
    const int n = level.nx + 1;
    Real* rx = level.row_x.data();
    Real* ry = level.row_y.data();
    const Real* inv = level.inv_diag.data();
    Real* d = level.d.data();
    auto update = [&](int j) {
      for (int c = 0; c < 2; ++c) {
        const std::size_t q = level.index(0, j, c);
        for (int i = 0; i < n; ++i) x[q + i] += d[q + i];
      }
    };
    const bool in_place = previous == d;
    for (int j = 0; j <= level.ny; ++j) {
      op.row(j, x, rx, ry);
      for (int c = 0; c < 2; ++c) {
        const std::size_t q = level.index(0, j, c);
        const Real* residual_row = c == 0 ? rx : ry;
        if (in_place) {
          chebyshev_row_in_place(n, alpha, beta, inv + q, b + q, residual_row, d + q);
        } else {
          chebyshev_row(n, alpha, beta, previous + q, inv + q, b + q, residual_row, d + q);
        }
      }
      if (j > 0) update(j - 1);
    }
    update(level.ny);
  });
}

// Chebyshev smoothing of A x = b (kSmoothingSteps steps); x = 0 on entry when `zero_start`.
template <class Real>
void smooth(LevelT<Real>& level, const Real* b, Real* x, bool zero_start) {
  const double sigma = level.theta / level.delta;
  const Real* previous = level.d.data();
  if (zero_start) {  // the first direction is D⁻¹b/θ: x holds it
    const Real* inv = level.inv_diag.data();
    const Real scale = static_cast<Real>(1.0 / level.theta);
    for (std::size_t k = 0; k < level.padded_dofs; ++k) x[k] = scale * inv[k] * b[k];
    previous = x;
  } else {
    chebyshev_step(level, b, x, previous, 0.0, 1.0 / level.theta);
  }
  double rho = 1.0 / sigma;
  for (int step = 1; step < kSmoothingSteps; ++step) {
    const double next = 1.0 / (2.0 * sigma - rho);
    chebyshev_step(level, b, x, previous, next * rho, 2.0 * next / level.delta);
    previous = level.d.data();
    rho = next;
  }
}

// Chebyshev interval from λ_max(D⁻¹A), estimated by the Rayleigh quotient vᵀAv / vᵀDv after
// power iterations. Uses level.b and level.x as work space.
inline void estimate_smoothing_interval(Level& level) {
  std::vector<double>& v = level.x;
  std::vector<double>& w = level.b;
  std::uint64_t state = 0x9E3779B97F4A7C15ull;
  for (std::size_t k = 0; k < level.padded_dofs; ++k) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    const double random = static_cast<double>(state >> 11) * 0x1.0p-53;  // [0, 1)
    v[k] = level.free_mask[k] * (random - 0.5);
  }
  std::vector<double> diagonal(level.padded_dofs, 0.0);
  for (std::size_t k = 0; k < level.padded_dofs; ++k) {
    if (level.inv_diag[k] != 0.0) diagonal[k] = 1.0 / level.inv_diag[k];
  }
  double lambda = 1.0;
  for (int it = 0; it < kPowerIterations; ++it) {
    apply(level, v.data(), w.data());
    double vav = 0.0, vdv = 0.0, norm = 0.0;
    for (std::size_t k = 0; k < level.padded_dofs; ++k) {  // v, w are 0 at fixed DOFs
      vav += v[k] * w[k];
      vdv += v[k] * v[k] * diagonal[k];
      w[k] *= level.inv_diag[k];
      norm += w[k] * w[k];
    }
    if (vdv == 0.0 || norm == 0.0) break;  // no free DOF
    lambda = vav / vdv;
    const double scale = 1.0 / std::sqrt(norm);
    for (std::size_t k = 0; k < level.padded_dofs; ++k) v[k] = w[k] * scale;
  }
  lambda = std::max(lambda, 1.0) * kEigenSafety;
  const double lower = lambda / kSmoothingRange;
  level.theta = 0.5 * (lambda + lower);
  level.delta = 0.5 * (lambda - lower);
  std::fill(v.begin(), v.end(), 0.0);
  std::fill(w.begin(), w.end(), 0.0);
}

}  // namespace cellmatrix::multigrid
