// Restriction, prolongation and the Galerkin coarse levels.
// Part of the multigrid solver (multigrid_solver.cpp has the overview). Header-only: the
// solver is one translation unit, so the kernels stay inlinable into the CG and V-cycle loops.
#pragma once

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "cellmatrix/substrate/multigrid/operators.hpp"

namespace cellmatrix::multigrid {

// Along x the interpolation is regular away from the far end: fine node 2k is coarse node k,
// fine node 2k + 1 lies midway between coarse nodes k and k + 1. The row loops use that
// pattern for fine nodes i < regular_fine(n) and coarse nodes k < regular_coarse(m) (n fine,
// m coarse nodes; the two last ones of each, where an odd element count leaves a coarse
// element of width 1, go by the tables); check_regular() verifies it against the tables.
inline int regular_fine(int n) {
  return std::max(0, n - 2) & ~1;
}
inline int regular_coarse(int m) {
  return std::max(0, m - 2);
}

template <class Real>
void check_regular(const Coarsening1D<Real>& c) {
  const int n = static_cast<int>(c.lo.size()), m = c.coarse_elements + 1;
  bool regular = true;
  for (int i = 0; i < regular_fine(n); ++i) {
    const bool even = i % 2 == 0;
    regular = regular && c.lo[i] == i / 2 && c.wlo[i] == (even ? Real(1) : Real(0.5)) &&
              (even ? c.whi[i] == Real(0) : c.hi[i] == i / 2 + 1 && c.whi[i] == Real(0.5));
  }
  for (int k = 0; k < regular_coarse(m); ++k) {
    regular = regular && c.at[k] == 2 * k && c.left[k] == (k == 0 ? Real(0) : Real(0.5)) &&
              c.right[k] == Real(0.5);
  }
  if (!regular) throw std::logic_error("multigrid: coarsening is not regular where assumed");
}

// Interpolation between a level and the next coarser one, with scratch rows.
template <class Real>
struct Transfer {
  Coarsening1D<Real> x, y;
  std::vector<Real> fine_row;    // one component of a fine node row, ghosts at both ends
  std::vector<Real> coarse_row;  // both components of a coarse node row
  Transfer(int nx, int ny)
      : x(nx),
        y(ny),
        fine_row(static_cast<std::size_t>(nx) + 3, Real(0)),
        coarse_row(2 * (static_cast<std::size_t>(x.coarse_elements) + 1), Real(0)) {
    check_regular(x);
  }
};

// rc[k] = Σ_i P_ik residual[i] along one row (residual[−1] = 0).
template <class Real>
void restrict_row(const Coarsening1D<Real>& cx, int m, const Real* __restrict residual,
                  Real* __restrict rc) {
  const Real half = Real(0.5);
  int k = 0;
  for (; k < regular_coarse(m); ++k) {
    rc[k] = half * residual[2 * k - 1] + residual[2 * k] + half * residual[2 * k + 1];
  }
  for (; k < m; ++k) {
    const int at = cx.at[k];
    rc[k] = cx.left[k] * residual[at - 1] + residual[at] + cx.right[k] * residual[at + 1];
  }
}

// row[i] += mask[i] · Σ_k P_ik rc[k] along one row.
template <class Real>
void prolongate_row(const Coarsening1D<Real>& cx, int n, const Real* __restrict rc,
                    const Real* __restrict mask, Real* __restrict row) {
  const Real half = Real(0.5);
  int i = 0;
  for (; i < regular_fine(n); i += 2) {
    const int k = i / 2;
    row[i] += mask[i] * rc[k];
    row[i + 1] += mask[i + 1] * (half * rc[k] + half * rc[k + 1]);
  }
  for (; i < n; ++i) row[i] += mask[i] * (cx.wlo[i] * rc[cx.lo[i]] + cx.whi[i] * rc[cx.hi[i]]);
}

// coarse.b ← Pᵀ (b − A x) of the fine level: per fine row, the residual is restricted along x
// and added to the one or two coarse rows the fine row interpolates from.
template <class Real>
void restrict_residual(LevelT<Real>& fine, Transfer<Real>& transfer, const Real* b, const Real* x,
                       LevelT<Real>& coarse) {
  std::fill(coarse.b.begin(), coarse.b.end(), Real(0));
  Real* bc = coarse.b.data();
  const Coarsening1D<Real>& cx = transfer.x;
  const Coarsening1D<Real>& cy = transfer.y;
  const int n = fine.nx + 1, m = coarse.nx + 1;
  Real* residual = transfer.fine_row.data() + 1;  // residual[−1] and residual[n] stay 0
  Real* restricted = transfer.coarse_row.data();
  with_operator(fine, [&](auto& op) {
    Real* rows[2] = {fine.row_x.data(), fine.row_y.data()};
    for (int j = 0; j <= fine.ny; ++j) {
      op.row(j, x, rows[0], rows[1]);
      for (int c = 0; c < 2; ++c) {
        const std::size_t q = fine.index(0, j, c);
        const Real* mask = fine.free_mask.data() + q;
        const Real* row = rows[c];
        for (int i = 0; i < n; ++i) residual[i] = mask[i] * (b[q + i] - row[i]);
        restrict_row(cx, m, residual, restricted + c * m);
      }
      for (int c = 0; c < 2; ++c) {
        const Real* rc = restricted + c * m;
        Real* lo = bc + coarse.index(0, cy.lo[j], c);
        const Real wlo = cy.wlo[j];
        for (int k = 0; k < m; ++k) lo[k] += wlo * rc[k];
        if (cy.whi[j] != Real(0)) {
          Real* hi = bc + coarse.index(0, cy.hi[j], c);
          const Real whi = cy.whi[j];
          for (int k = 0; k < m; ++k) hi[k] += whi * rc[k];
        }
      }
    }
  });
  const Real* cmask = coarse.free_mask.data();
  for (std::size_t k = 0; k < coarse.padded_dofs; ++k) bc[k] *= cmask[k];
}

// x ← x + P coarse.x on the fine level: per fine row, interpolate along y into the scratch
// row, then along x.
template <class Real>
void prolongate_add(const LevelT<Real>& coarse, Transfer<Real>& transfer, const LevelT<Real>& fine,
                    Real* x) {
  const Real* xc = coarse.x.data();
  const Coarsening1D<Real>& cx = transfer.x;
  const Coarsening1D<Real>& cy = transfer.y;
  const int n = fine.nx + 1, m = coarse.nx + 1;
  Real* rc = transfer.coarse_row.data();
  for (int j = 0; j <= fine.ny; ++j) {
    const Real wlo = cy.wlo[j], whi = cy.whi[j];
    for (int c = 0; c < 2; ++c) {
      const Real* lo = xc + coarse.index(0, cy.lo[j], c);
      const Real* hi = xc + coarse.index(0, cy.hi[j], c);
      for (int k = 0; k < m; ++k) rc[k] = wlo * lo[k] + whi * hi[k];
      const std::size_t q = fine.index(0, j, c);
      prolongate_row(cx, n, rc, fine.free_mask.data() + q, x + q);
    }
  }
}

// Galerkin coarse level: a coarse DOF is fixed where the fine DOF at its node is; A_c = Pᵀ A P.
// Only the self and forward blocks are accumulated (the backward ones are their transposes,
// up to rounding); the self block's xy and yx entries are averaged.
inline Level coarsen(const Level& fine, const Coarsening1D<double>& cx,
                     const Coarsening1D<double>& cy) {
  Level coarse = make_level(cx.coarse_elements, cy.coarse_elements);
  for (int j = 0; j <= coarse.ny; ++j) {
    for (int i = 0; i <= coarse.nx; ++i) {
      for (int r = 0; r < 2; ++r) {
        coarse.fixed[2 * static_cast<std::size_t>(coarse.node(i, j)) + r] =
            fine.is_fixed(cx.at[i], cy.at[j], r) ? 1 : 0;
      }
    }
  }
  coarse.stencil.assign(static_cast<std::size_t>(kStencilPlanes) * coarse.plane, 0.0);
  double* planes[kStencilPlanes];
  for (int k = 0; k < kStencilPlanes; ++k) planes[k] = coarse.stencil_plane(k);
  for (int j = 0; j <= fine.ny; ++j) {
    for (int i = 0; i <= fine.nx; ++i) {
      const int pi[2] = {cx.lo[i], cx.hi[i]}, pj[2] = {cy.lo[j], cy.hi[j]};
      const double wi[2] = {cx.wlo[i], cx.whi[i]}, wj[2] = {cy.wlo[j], cy.whi[j]};
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          double block[4];
          operator_block(fine, i, j, dx, dy, block);
          if (block[0] == 0.0 && block[1] == 0.0 && block[2] == 0.0 && block[3] == 0.0) continue;
          const int mi = i + dx, mj = j + dy;
          const int qi[2] = {cx.lo[mi], cx.hi[mi]}, qj[2] = {cy.lo[mj], cy.hi[mj]};
          const double vi[2] = {cx.wlo[mi], cx.whi[mi]}, vj[2] = {cy.wlo[mj], cy.whi[mj]};
          for (int a = 0; a < 4; ++a) {
            const double wa = wi[a & 1] * wj[a >> 1];
            if (wa == 0.0) continue;
            const int ci = pi[a & 1], cj = pj[a >> 1], p = coarse.padded(ci, cj);
            for (int bq = 0; bq < 4; ++bq) {
              const double w = wa * vi[bq & 1] * vj[bq >> 1];
              if (w == 0.0) continue;
              const int ox = qi[bq & 1] - ci, oy = qj[bq >> 1] - cj;
              if (ox < -1 || ox > 1 || oy < -1 || oy > 1) {
                throw std::logic_error("multigrid: Galerkin product left the 9-node stencil");
              }
              if (ox == 0 && oy == 0) {
                planes[kSelfXX][p] += w * block[0];
                planes[kSelfXY][p] += 0.5 * w * (block[1] + block[2]);
                planes[kSelfYY][p] += w * block[3];
              } else if (const int f = forward_index(ox, oy); f >= 0) {
                for (int k = 0; k < 4; ++k) planes[forward_plane(f, 0, 0) + k][p] += w * block[k];
              }
            }
          }
        }
      }
    }
  }
  // Rows and columns of fixed coarse DOFs (P has zero columns there) stay 0.
  for (int j = 0; j <= coarse.ny; ++j) {
    for (int i = 0; i <= coarse.nx; ++i) {
      const int p = coarse.padded(i, j);
      const bool fx = coarse.is_fixed(i, j, 0), fy = coarse.is_fixed(i, j, 1);
      if (fx) planes[kSelfXX][p] = 0.0;
      if (fx || fy) planes[kSelfXY][p] = 0.0;
      if (fy) planes[kSelfYY][p] = 0.0;
      for (int f = 0; f < 4; ++f) {
        const int mi = i + kForward[f][0], mj = j + kForward[f][1];
        const bool inside = mi >= 0 && mj >= 0 && mi <= coarse.nx && mj <= coarse.ny;
        for (int r = 0; r < 2; ++r) {
          for (int c = 0; c < 2; ++c) {
            if (!inside || coarse.is_fixed(i, j, r) || coarse.is_fixed(mi, mj, c)) {
              planes[forward_plane(f, r, c)][p] = 0.0;
            }
          }
        }
      }
    }
  }
  finish_level(coarse);
  return coarse;
}

}  // namespace cellmatrix::multigrid
