// The rigid-body-mode balancing correction for bodies held by a few pinned DOFs.
// Part of the multigrid solver (multigrid_solver.cpp has the overview). Header-only: the
// solver is one translation unit, so the kernels stay inlinable into the CG and V-cycle loops.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "cellmatrix/substrate/multigrid/operators.hpp"

namespace cellmatrix::multigrid {

// Balancing correction with the rigid-body modes (BNN form, as in Tang et al. 2009: z = PᵀVPr
// + Qr with Q = Z E⁻¹ Zᵀ, E = ZᵀKZ, P = I − KQ, V the V-cycle), for bodies held only by a few
// pinned DOFs (the uniaxial stretch). There the translations and the rotation, pinned at
// single nodes, are near-null modes whose energy the coarse grids overestimate by a factor
// ~log(size); Z (the rigid modes, zero at fixed DOFs) removes them. KZ is non-zero only next
// to the fixed DOFs, Zᵀr and Zγ need no storage: two passes over a vector per iteration.
class RigidModeDeflation {
 public:
  static constexpr int kMaxFixedDofs = 64;

  bool active() const { return active_; }

  // Uses fine.x and fine.b as scratch.
  void setup(Level& fine) {
    active_ = false;
    index_.clear();
    kz_.clear();
    saved_.clear();
    const auto fixed_count = std::count(fine.fixed.begin(), fine.fixed.end(), 1);
    if (fixed_count == 0 || fixed_count > kMaxFixedDofs) return;
    centre_x_ = 0.5 * fine.nx;
    centre_y_ = 0.5 * fine.ny;
    scale_ = 2.0 / std::max(fine.nx, fine.ny);
    std::vector<double> kz[3];
    double largest[3] = {0, 0, 0};
    for (int k = 0; k < 3; ++k) {
      std::fill(fine.x.begin(), fine.x.end(), 0.0);
      const double unit[3] = {k == 0 ? 1.0 : 0.0, k == 1 ? 1.0 : 0.0, k == 2 ? 1.0 : 0.0};
      add_modes(fine, unit, fine.x.data());
      kz[k].assign(fine.padded_dofs, 0.0);
      apply(fine, fine.x.data(), kz[k].data());
      for (double v : kz[k]) largest[k] = std::max(largest[k], std::abs(v));
    }
    std::fill(fine.x.begin(), fine.x.end(), 0.0);
    for (std::size_t d = 0; d < fine.padded_dofs; ++d) {
      bool keep = false;
      for (int k = 0; k < 3; ++k) keep = keep || std::abs(kz[k][d]) > 1e-10 * largest[k];
      if (!keep) continue;  // rounding of K times a rigid motion
      index_.push_back(d);
      for (int k = 0; k < 3; ++k) kz_.push_back(kz[k][d]);
    }
    saved_.assign(index_.size(), 0.0);
    // E = Zᵀ(KZ), symmetrised, and its inverse (Cholesky; inactive unless SPD).
    double e[3][3];
    for (int k = 0; k < 3; ++k) {
      std::fill(fine.b.begin(), fine.b.end(), 0.0);
      for (std::size_t s = 0; s < index_.size(); ++s) fine.b[index_[s]] = kz_[3 * s + k];
      double g[3];
      rigid_dot(fine, fine.b.data(), g);
      for (int l = 0; l < 3; ++l) e[l][k] = g[l];
    }
    std::fill(fine.b.begin(), fine.b.end(), 0.0);
    double l[3][3] = {};
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j <= i; ++j) {
        double sum = 0.5 * (e[i][j] + e[j][i]);
        for (int k = 0; k < j; ++k) sum -= l[i][k] * l[j][k];
        if (i == j) {
          if (!(sum > 1e-12 * std::max({e[0][0], e[1][1], e[2][2]}))) return;
          l[i][i] = std::sqrt(sum);
        } else {
          l[i][j] = sum / l[j][j];
        }
      }
    }
    for (int col = 0; col < 3; ++col) {  // E⁻¹ column by column
      double y[3];
      for (int i = 0; i < 3; ++i) {
        double sum = i == col ? 1.0 : 0.0;
        for (int k = 0; k < i; ++k) sum -= l[i][k] * y[k];
        y[i] = sum / l[i][i];
      }
      for (int i = 2; i >= 0; --i) {
        double sum = y[i];
        for (int k = i + 1; k < 3; ++k) sum -= l[k][i] * y[k];
        y[i] = sum / l[i][i];
      }
      for (int i = 0; i < 3; ++i) e_inverse_[i][col] = y[i];
    }
    active_ = true;
  }

  // z ← PᵀVPr + Qr; r is left as it was.
  template <class VCycle>
  void precondition(Level& fine, double* r, double* z, VCycle&& vcycle) {
    double g[3], c[3];
    rigid_dot(fine, r, g);
    multiply_inverse(g, c);
    for (std::size_t s = 0; s < index_.size(); ++s) {  // r ← P r (only next to fixed DOFs)
      saved_[s] = r[index_[s]];
      r[index_[s]] -= kz_[3 * s] * c[0] + kz_[3 * s + 1] * c[1] + kz_[3 * s + 2] * c[2];
    }
    vcycle(r, z);
    for (std::size_t s = 0; s < index_.size(); ++s) r[index_[s]] = saved_[s];
    double h[3] = {0, 0, 0};  // (KZ)ᵀ z
    for (std::size_t s = 0; s < index_.size(); ++s) {
      for (int k = 0; k < 3; ++k) h[k] += kz_[3 * s + k] * z[index_[s]];
    }
    double eh[3];
    multiply_inverse(h, eh);
    const double gamma[3] = {c[0] - eh[0], c[1] - eh[1], c[2] - eh[2]};
    add_modes(fine, gamma, z);
  }

 private:
  void multiply_inverse(const double in[3], double out[3]) const {
    for (int i = 0; i < 3; ++i) {
      out[i] = e_inverse_[i][0] * in[0] + e_inverse_[i][1] * in[1] + e_inverse_[i][2] * in[2];
    }
  }
  // g ← Zᵀ v (v is 0 at fixed DOFs). Modes: x and y translation, rotation (−ȳ, x̄) about the
  // centre in units of half the longer side.
  void rigid_dot(const Level& fine, const double* v, double g[3]) const {
    g[0] = g[1] = g[2] = 0.0;
    for (int j = 0; j <= fine.ny; ++j) {
      const double* vx = v + fine.index(0, j, 0);
      const double* vy = v + fine.index(0, j, 1);
      double sx = 0.0, sy = 0.0, sxy = 0.0;
      for (int i = 0; i <= fine.nx; ++i) {
        sx += vx[i];
        sy += vy[i];
        sxy += (i - centre_x_) * vy[i];
      }
      g[0] += sx;
      g[1] += sy;
      g[2] += scale_ * (sxy - (j - centre_y_) * sx);
    }
  }
  // z ← z + Z γ at the free DOFs.
  void add_modes(const Level& fine, const double gamma[3], double* z) const {
    for (int j = 0; j <= fine.ny; ++j) {
      for (int c = 0; c < 2; ++c) {
        const std::size_t q = fine.index(0, j, c);
        const double* mask = fine.free_mask.data() + q;
        double* row = z + q;
        if (c == 0) {
          const double ux = gamma[0] - gamma[2] * scale_ * (j - centre_y_);
          for (int i = 0; i <= fine.nx; ++i) row[i] += mask[i] * ux;
        } else {
          for (int i = 0; i <= fine.nx; ++i) {
            row[i] += mask[i] * (gamma[1] + gamma[2] * scale_ * (i - centre_x_));
          }
        }
      }
    }
  }

  bool active_ = false;
  double centre_x_ = 0, centre_y_ = 0, scale_ = 1;
  std::vector<std::size_t> index_;  // padded DOFs where KZ ≠ 0
  std::vector<double> kz_;          // 3 per index
  std::vector<double> saved_;       // r at index_ during the V-cycle
  double e_inverse_[3][3] = {};
};

}  // namespace cellmatrix::multigrid
