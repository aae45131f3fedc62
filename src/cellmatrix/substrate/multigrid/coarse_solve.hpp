// The coarsest level's direct solve.
// Part of the multigrid solver (multigrid_solver.cpp has the overview). Header-only: the
// solver is one translation unit, so the kernels stay inlinable into the CG and V-cycle loops.
#pragma once

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "cellmatrix/substrate/multigrid/operators.hpp"

namespace cellmatrix::multigrid {

// Banded Cholesky factor of the coarsest level's matrix (identity at fixed DOFs).
class BandedCholesky {
 public:
  void factor(const Level& level) {
    nx_ = level.nx;
    ny_ = level.ny;
    transposed_ = level.ny < level.nx;  // number along the shorter side first
    n_ = level.dof_count();
    band_ = std::min(2 * ((transposed_ ? ny_ : nx_) + 2) + 1, n_ - 1);
    const std::size_t width = static_cast<std::size_t>(band_) + 1;
    l_.assign(static_cast<std::size_t>(n_) * width, 0.0);
    work_.assign(static_cast<std::size_t>(n_), 0.0);
    for (int j = 0; j <= ny_; ++j) {
      for (int i = 0; i <= nx_; ++i) {
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            if (i + dx < 0 || j + dy < 0 || i + dx > nx_ || j + dy > ny_) continue;
            double block[4];
            operator_block(level, i, j, dx, dy, block);
            for (int r = 0; r < 2; ++r) {
              for (int c = 0; c < 2; ++c) {
                const int row = index(i, j, r), col = index(i + dx, j + dy, c);
                if (col <= row) entry(row, col) = block[2 * r + c];
              }
            }
          }
        }
        for (int r = 0; r < 2; ++r) {
          if (level.is_fixed(i, j, r)) entry(index(i, j, r), index(i, j, r)) = 1.0;
        }
      }
    }
    // Row by row: L_ij = (A_ij − Σ_k L_ik L_jk) / L_jj over k = max(0, i − band) … j − 1.
    for (int i = 0; i < n_; ++i) {
      double* li = &l_[static_cast<std::size_t>(i) * width];  // li[i − j] = L_ij
      const int first = std::max(0, i - band_);
      for (int j = first; j <= i; ++j) {
        const double* lj = &l_[static_cast<std::size_t>(j) * width];
        double sum = li[i - j];
        for (int k = first; k < j; ++k) sum -= li[i - k] * lj[j - k];
        if (j < i) {
          li[i - j] = sum / lj[0];
        } else {
          // A numerically singular pivot (a rigid motion left free): keep the factor SPD.
          const double diagonal = li[0];
          li[0] = sum > 1e-13 * diagonal ? std::sqrt(sum) : std::sqrt(std::max(diagonal, 1e-300));
        }
      }
    }
  }

  // x ← A⁻¹ b (padded vectors of the coarsest level, in its precision; the factor and the
  // substitutions are in double).
  template <class Real>
  void solve(const LevelT<Real>& level, const Real* b, Real* x) {
    const std::size_t width = static_cast<std::size_t>(band_) + 1;
    double* y = work_.data();
    for (int j = 0; j <= ny_; ++j) {
      for (int i = 0; i <= nx_; ++i) {
        for (int r = 0; r < 2; ++r) y[index(i, j, r)] = b[level.index(i, j, r)];
      }
    }
    for (int i = 0; i < n_; ++i) {  // L y = b
      const double* li = &l_[static_cast<std::size_t>(i) * width];
      double sum = y[i];
      for (int k = std::max(0, i - band_); k < i; ++k) sum -= li[i - k] * y[k];
      y[i] = sum / li[0];
    }
    for (int i = n_ - 1; i >= 0; --i) {  // Lᵀ x = y
      const double* li = &l_[static_cast<std::size_t>(i) * width];
      y[i] /= li[0];
      const double yi = y[i];
      for (int k = std::max(0, i - band_); k < i; ++k) y[k] -= li[i - k] * yi;
    }
    for (int j = 0; j <= ny_; ++j) {
      for (int i = 0; i <= nx_; ++i) {
        for (int r = 0; r < 2; ++r) {
          const std::size_t p = level.index(i, j, r);
          x[p] = static_cast<Real>(level.free_mask[p] * y[index(i, j, r)]);
        }
      }
    }
  }

 private:
  int index(int i, int j, int r) const {
    return 2 * (transposed_ ? j + i * (ny_ + 1) : i + j * (nx_ + 1)) + r;
  }
  double& entry(int row, int col) {  // col ≤ row
    return l_[static_cast<std::size_t>(row) * (band_ + 1) + (row - col)];
  }
  int nx_ = 0, ny_ = 0, n_ = 0, band_ = 0;
  bool transposed_ = false;
  std::vector<double> l_;  // row i: L_i,i−k at k = 0..band
  std::vector<double> work_;
};

}  // namespace cellmatrix::multigrid
