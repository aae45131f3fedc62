// The operators of a level (level 0 matrix-free from the element moduli, coarse levels as
// stored Galerkin stencils), the node-row kernels and the check of the element split.
// Part of the multigrid solver (multigrid_solver.cpp has the overview). Header-only: the
// solver is one translation unit, so the kernels stay inlinable into the CG and V-cycle loops.
#pragma once

#include <cmath>
#include <stdexcept>
#include <vector>

#include "cellmatrix/substrate/elastic_problem.hpp"
#include "cellmatrix/substrate/multigrid/level.hpp"

namespace cellmatrix::multigrid {

// ---- Operators. row(j, u, out_x, out_y): A u at the nodes of row j, called for j = 0, 1, …,
// ny in this order; u is 0 at fixed and ghost DOFs.

template <class Real>
struct StencilOperator {
  const LevelT<Real>& level;
  void row(int j, const Real* u, Real* out_x, Real* out_y) const {
    const int n = level.nx + 1;
    const int p = level.padded(0, j);
    const Real* ux = u + p;
    const Real* uy = ux + level.plane;
    auto plane = [&](int k) { return level.stencil_plane(k) + p; };
    std::fill(out_x, out_x + n, Real(0));
    std::fill(out_y, out_y + n, Real(0));
    accumulate(n, plane(kSelfXX), plane(kSelfXY), plane(kSelfXY), plane(kSelfYY), ux, uy, out_x,
               out_y);
    for (int f = 0; f < 4; ++f) {
      const int offset = kForward[f][0] + kForward[f][1] * level.px;
      const Real *fxx = plane(forward_plane(f, 0, 0)), *fxy = plane(forward_plane(f, 0, 1));
      const Real *fyx = plane(forward_plane(f, 1, 0)), *fyy = plane(forward_plane(f, 1, 1));
      accumulate(n, fxx, fxy, fyx, fyy, ux + offset, uy + offset, out_x, out_y);
      // Backward neighbour: the transposed forward block stored at that neighbour.
      accumulate(n, fxx - offset, fyx - offset, fxy - offset, fyy - offset, ux - offset,
                 uy - offset, out_x, out_y);
    }
  }
  // (out_x, out_y) += [[a, b], [c, d]] · (ux, uy) along a row; restrict lets the loop
  // vectorise (too many pointers for run-time alias checks).
  static void accumulate(int n, const Real* __restrict a, const Real* __restrict b,
                         const Real* __restrict c, const Real* __restrict d,
                         const Real* __restrict ux, const Real* __restrict uy,
                         Real* __restrict out_x, Real* __restrict out_y) {
    for (int i = 0; i < n; ++i) {
      out_x[i] += a[i] * ux[i] + b[i] * uy[i];
      out_y[i] += c[i] * ux[i] + d[i] * uy[i];
    }
  }
};

// Plane-stress bilinear square element (h = 1, E = 1, c = 1/(1 − ν²)), split exactly into the
// one-point part B(0)ᵀ D B(0) and the hourglass part c·(3 − ν)/24 · γγᵀ per component with
// γ = (1, −1, 1, −1) over the corners: per element the half stresses A = σxx/2, B = σyy/2,
// T = τxy/2 at the centre and the hourglass forces Hx, Hy give the corner forces
//   corner 0 (lower left):  (−A − T + Hx, −B − T + Hy)
//   corner 1 (lower right): ( A − T − Hx, −B + T − Hy)
//   corner 2 (upper right): ( A + T + Hx,  B + T + Hy)
//   corner 3 (upper left):  (−A + T − Hx,  B − T − Hy)
// About 50 flops per node instead of 64 multiply-adds with E_e·K_unit blocks. Element rows
// are computed once, each node row gathers from the one below and its own. The rows of fixed
// DOFs are not zeroed here (callers mask them). check_element_operator() verifies the split
// against unit_element_stiffness at setup.
template <class Real>
class ElementOperator {
 public:
  explicit ElementOperator(LevelT<Real>& level) : level_(level) {
    const double nu = level.poisson, c = 1.0 / (1.0 - nu * nu);
    nu_ = static_cast<Real>(nu);
    ca_ = static_cast<Real>(0.25 * c);
    ct_ = static_cast<Real>(0.125 * c * (1.0 - nu));
    ch_ = static_cast<Real>(c * (3.0 - nu) / 24.0);
  }

  void row(int j, const Real* u, Real* out_x, Real* out_y) {
    ElementRow<Real>* rows = level_.element_rows;
    below_ = j == 0 ? &rows[2] : above_;
    above_ = j == level_.ny ? &rows[2] : (below_ == &rows[0] ? &rows[1] : &rows[0]);
    if (j < level_.ny) element_row(j, u, *above_);
    gather(level_.nx + 1, *below_, *above_, out_x, out_y);
  }

 private:
  void element_row(int j, const Real* u, ElementRow<Real>& out) const {
    const Real* lower = u + level_.padded(0, j);      // corners 0 (i) and 1 (i + 1)
    const Real* upper = u + level_.padded(0, j + 1);  // corners 3 (i) and 2 (i + 1)
    element_kernel(level_.nx, lower, lower + level_.plane, upper, upper + level_.plane,
                   level_.modulus_row(j), out.a.data() + 1, out.b.data() + 1, out.t.data() + 1,
                   out.hx.data() + 1, out.hy.data() + 1);
  }

  // The kernels take restrict pointers so that they vectorise (too many pointers for run-time
  // alias checks).
  void element_kernel(int n, const Real* __restrict lx, const Real* __restrict ly,
                      const Real* __restrict ux, const Real* __restrict uy,
                      const Real* __restrict modulus, Real* __restrict a, Real* __restrict b,
                      Real* __restrict t, Real* __restrict hx, Real* __restrict hy) const {
    const Real nu = nu_, ca = ca_, ct = ct_, ch = ch_;
    for (int i = 0; i < n; ++i) {
      const Real u0x = lx[i], u1x = lx[i + 1], u2x = ux[i + 1], u3x = ux[i];
      const Real u0y = ly[i], u1y = ly[i + 1], u2y = uy[i + 1], u3y = uy[i];
      const Real ax = u2x - u0x, bx = u1x - u3x, ay = u2y - u0y, by = u3y - u1y;
      const Real exx = ax + bx, eyy = ay + by, gxy = (ax - bx) + (ay - by);  // 2ε, 2γ
      const Real e = modulus[i];
      a[i] = e * ca * (exx + nu * eyy);
      b[i] = e * ca * (nu * exx + eyy);
      t[i] = e * ct * gxy;
      hx[i] = e * ch * ((u0x + u2x) - (u1x + u3x));
      hy[i] = e * ch * ((u0y + u2y) - (u1y + u3y));
    }
  }

  // Node i: south-west element i − 1 and south-east element i below (their corners 2, 3),
  // north-west i − 1 and north-east i above (corners 1, 0); element k sits at index k + 1.
  static void gather(int n, const ElementRow<Real>& below, const ElementRow<Real>& above,
                     Real* __restrict out_x, Real* __restrict out_y) {
    const Real* __restrict sa = below.a.data();
    const Real* __restrict sb = below.b.data();
    const Real* __restrict st = below.t.data();
    const Real* __restrict shx = below.hx.data();
    const Real* __restrict shy = below.hy.data();
    const Real* __restrict na = above.a.data();
    const Real* __restrict nb = above.b.data();
    const Real* __restrict nt = above.t.data();
    const Real* __restrict nhx = above.hx.data();
    const Real* __restrict nhy = above.hy.data();
    for (int i = 0; i < n; ++i) {
      const int w = i, e = i + 1;
      out_x[i] = (sa[w] - sa[e] - na[e] + na[w]) + (st[w] + st[e] - nt[e] - nt[w]) +
                 (shx[w] - shx[e] + nhx[e] - nhx[w]);
      out_y[i] = (sb[w] + sb[e] - nb[e] - nb[w]) + (st[w] - st[e] - nt[e] + nt[w]) +
                 (shy[w] - shy[e] + nhy[e] - nhy[w]);
    }
  }

  LevelT<Real>& level_;
  Real nu_, ca_, ct_, ch_;
  ElementRow<Real>* below_ = nullptr;
  ElementRow<Real>* above_ = nullptr;
};

template <class Real, class F>
void with_operator(LevelT<Real>& level, F&& f) {
  if (level.elementwise) {
    ElementOperator<Real> op(level);
    f(op);
  } else {
    StencilOperator<Real> op{level};
    f(op);
  }
}

// 2×2 block of A between node (i, j) and node (i+dx, j+dy), fixed rows and columns zeroed.
template <class Real>
void operator_block(const LevelT<Real>& level, int i, int j, int dx, int dy, double out[4]) {
  out[0] = out[1] = out[2] = out[3] = 0.0;
  const int mi = i + dx, mj = j + dy;
  if (mi < 0 || mj < 0 || mi > level.nx || mj > level.ny) return;
  if (level.elementwise) {
    constexpr int kCorner[2][2] = {{0, 3}, {1, 2}};  // [x offset][y offset] in the element
    for (int ej = std::max(j, mj) - 1; ej <= std::min(j, mj); ++ej) {
      for (int ei = std::max(i, mi) - 1; ei <= std::min(i, mi); ++ei) {
        if (ei < 0 || ej < 0 || ei >= level.nx || ej >= level.ny) continue;
        const double e = level.modulus(ei, ej);
        const int a = kCorner[i - ei][j - ej], b = kCorner[mi - ei][mj - ej];
        for (int r = 0; r < 2; ++r) {
          for (int c = 0; c < 2; ++c) out[2 * r + c] += e * level.unit[(2 * a + r) * 8 + 2 * b + c];
        }
      }
    }
  } else if (dx == 0 && dy == 0) {
    const int p = level.padded(i, j);
    out[0] = level.stencil_plane(kSelfXX)[p];
    out[1] = out[2] = level.stencil_plane(kSelfXY)[p];
    out[3] = level.stencil_plane(kSelfYY)[p];
  } else if (const int f = forward_index(dx, dy); f >= 0) {
    for (int k = 0; k < 4; ++k) {
      out[k] = level.stencil_plane(forward_plane(f, 0, 0) + k)[level.padded(i, j)];
    }
  } else {
    const int b = forward_index(-dx, -dy);  // transposed forward block of the neighbour
    for (int r = 0; r < 2; ++r) {
      for (int c = 0; c < 2; ++c) {
        out[2 * r + c] = level.stencil_plane(forward_plane(b, c, r))[level.padded(mi, mj)];
      }
    }
  }
  for (int r = 0; r < 2; ++r) {
    for (int c = 0; c < 2; ++c) {
      if (level.is_fixed(i, j, r) || level.is_fixed(mi, mj, c)) out[2 * r + c] = 0.0;
    }
  }
}

// Masks and inverse diagonal from the fixed DOFs and the operator.
template <class Real>
void finish_level(LevelT<Real>& level) {
  for (int j = 0; j <= level.ny; ++j) {
    for (int i = 0; i <= level.nx; ++i) {
      double block[4];
      operator_block(level, i, j, 0, 0, block);
      for (int r = 0; r < 2; ++r) {
        if (level.is_fixed(i, j, r)) continue;
        const double diagonal = block[3 * r];
        if (!(diagonal > 0.0)) {
          throw std::invalid_argument("multigrid: a free DOF without stiffness (modulus ≤ 0?)");
        }
        level.free_mask[level.index(i, j, r)] = Real(1);
        level.inv_diag[level.index(i, j, r)] = static_cast<Real>(1.0 / diagonal);
      }
    }
  }
}

// ---- Kernels over the node rows of a level.

// y ← A u, 0 at fixed DOFs.
template <class Real>
void apply(LevelT<Real>& level, const Real* u, Real* y) {
  with_operator(level, [&](auto& op) {
    const int n = level.nx + 1;
    Real* rx = level.row_x.data();
    Real* ry = level.row_y.data();
    for (int j = 0; j <= level.ny; ++j) {
      op.row(j, u, rx, ry);
      const std::size_t q = level.index(0, j, 0), qy = q + level.plane;
      const Real* mx = level.free_mask.data() + q;
      const Real* my = level.free_mask.data() + qy;
      for (int i = 0; i < n; ++i) {
        y[q + i] = mx[i] * rx[i];
        y[qy + i] = my[i] * ry[i];
      }
    }
  });
}

// p ← z + β·p and q ← A p (0 at fixed DOFs) in one sweep, p one node row ahead of q;
// returns pᵀq.
inline double update_and_apply(Level& level, const double* z, double beta, double* p, double* q) {
  double pq = 0.0;
  with_operator(level, [&](auto& op) {
    const int n = level.nx + 1;
    double* rx = level.row_x.data();
    double* ry = level.row_y.data();
    auto update = [&](int j) {
      for (int c = 0; c < 2; ++c) {
        const std::size_t k = level.index(0, j, c);
        for (int i = 0; i < n; ++i) p[k + i] = z[k + i] + beta * p[k + i];
      }
    };
    update(0);
    for (int j = 0; j <= level.ny; ++j) {
      if (j < level.ny) update(j + 1);
      op.row(j, p, rx, ry);
      const std::size_t k = level.index(0, j, 0), ky = k + level.plane;
      const double* mx = level.free_mask.data() + k;
      const double* my = level.free_mask.data() + ky;
      for (int i = 0; i < n; ++i) {
        q[k + i] = mx[i] * rx[i];
        q[ky + i] = my[i] * ry[i];
        pq += p[k + i] * q[k + i] + p[ky + i] * q[ky + i];
      }
    }
  });
  return pq;
}

// ---- Setup.

// The split element operator must reproduce unit_element_stiffness: apply it to the unit
// vectors of a single free element.
inline void check_element_operator(double poisson, const ElementMatrix& unit) {
  Level level = make_level(1, 1);
  level.elementwise = true;
  level.unit = unit;
  level.poisson = poisson;
  level.moduli = {1.0};
  for (ElementRow<double>& row : level.element_rows) row.resize(1);
  const int corner[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (const auto& node : corner) {
    for (int r = 0; r < 2; ++r) level.free_mask[level.index(node[0], node[1], r)] = 1.0;
  }
  double scale = 0.0;
  for (double k : unit) scale = std::max(scale, std::abs(k));
  std::vector<double> u(level.padded_dofs, 0.0), y(level.padded_dofs, 0.0);
  for (int col = 0; col < 8; ++col) {
    const std::size_t pc = level.index(corner[col / 2][0], corner[col / 2][1], col % 2);
    u[pc] = 1.0;
    apply(level, u.data(), y.data());
    u[pc] = 0.0;
    for (int row = 0; row < 8; ++row) {
      const std::size_t pr = level.index(corner[row / 2][0], corner[row / 2][1], row % 2);
      if (std::abs(y[pr] - unit[row * 8 + col]) > 1e-12 * scale) {
        throw std::logic_error("multigrid: element operator does not match unit_element_stiffness");
      }
    }
  }
}

inline double dot(std::size_t n, const double* a, const double* b) {
  double s = 0.0;
  for (std::size_t k = 0; k < n; ++k) s += a[k] * b[k];
  return s;
}

}  // namespace cellmatrix::multigrid
