// Conjugate gradients preconditioned by one V-cycle of a geometric multigrid on the structured
// grid (linear_solver.hpp).
//
// Levels. Level 0 is the mesh itself; level l+1 coarsens level l by 2 in each direction: its
// nodes sit at the fine nodes 0, 2, 4, … and always at the last fine node, so an odd number of
// elements leaves one coarse element of width 1 at the end (ceil(n/2) coarse elements; the
// border stays the border). Coarsening stops once a level has ≤ 2000 DOFs.
//
// Operators. Level 0 applies K matrix-free from the per-element moduli and the unit element
// matrix (no stored matrix: 8 bytes per element). Coarse levels are Galerkin products
// A_c = Pᵀ A P stored as a 9-node stencil per node (nine 2×2 blocks: the 18 couplings of each
// DOF row); they stay 9-node stencils because every fine node interpolates from adjacent
// coarse nodes. Galerkin coarse operators follow moduli jumps and gradients without any
// averaging rule and make the two-grid correction an A-orthogonal projection.
//
// Fixed DOFs. In the multigrid the operator of a level has the rows and columns of its fixed
// DOFs removed (zero) and every vector keeps 0 there. A coarse DOF is fixed when some fixed
// fine DOF (same component) has it as its nearest coarse node (a fine node between two coarse
// nodes counts the lower one): a fixed border stays the fixed border, and a body held by a few
// pinned DOFs stays pinned on every level. Prolongation P is bilinear interpolation with the
// rows of fixed fine DOFs and the columns of fixed coarse DOFs zeroed; restriction is exactly
// Pᵀ.
//
// Smoother: Chebyshev polynomial of degree 2 in D⁻¹A (D = diag A) on [λ/4, λ], λ = 1.1 × a
// Rayleigh-quotient estimate of λ_max(D⁻¹A) after 20 power iterations at setup; the same
// polynomial before and after the coarse correction (2 + 2 steps), so the V-cycle is a
// symmetric positive definite preconditioner. Coarsest level: banded Cholesky factor
// (DOFs numbered along the shorter side first), computed at setup.
//
// Vectors are padded with a ring of ghost nodes held at 0 (and level 0's moduli with a ring of
// ghost elements of modulus 0), so the loops over nodes need no branches. solve() allocates
// nothing; everything runs on one thread.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "cellmatrix/substrate/linear_solver.hpp"

namespace cellmatrix {
namespace {

constexpr int kCoarsestMaxDofs = 2000;
constexpr int kStencil = 36;  // 9 blocks of 2×2 (row-major), block (dx, dy) at 4·((dy+1)·3 + dx+1)
constexpr double kSmoothingRange = 4.0;
constexpr double kEigenSafety = 1.1;
constexpr int kPowerIterations = 20;

constexpr int block_offset(int dx, int dy) {
  return 4 * ((dy + 1) * 3 + (dx + 1));
}

// 1D coarsening of n elements (nodes 0..n): fine node i interpolates from coarse nodes lo[i]
// and hi[i] with weights wlo[i] and whi[i] (hi = lo and whi = 0 where i is a coarse node).
struct Coarsening1D {
  int coarse_elements = 0;
  std::vector<int> lo, hi;
  std::vector<double> wlo, whi;

  explicit Coarsening1D(int n) : coarse_elements((n + 1) / 2) {
    const std::size_t nodes = static_cast<std::size_t>(n) + 1;
    lo.resize(nodes);
    hi.resize(nodes);
    wlo.resize(nodes);
    whi.resize(nodes);
    for (int i = 0; i <= n; ++i) {
      if (i == n || i % 2 == 0) {  // coarse node i/2, or the last coarse node
        lo[i] = hi[i] = i == n ? coarse_elements : i / 2;
        wlo[i] = 1.0;
        whi[i] = 0.0;
      } else {  // odd i < n: midway between coarse nodes (i−1)/2 and (i+1)/2 (at i+1 ≤ n)
        lo[i] = (i - 1) / 2;
        hi[i] = lo[i] + 1;
        wlo[i] = whi[i] = 0.5;
      }
    }
  }
};

struct Level {
  int nx = 0, ny = 0;  // elements
  int px = 0;          // padded nodes per row (nx + 3)
  std::size_t padded_dofs = 0;
  bool elementwise = false;         // level 0 of a multilevel hierarchy
  std::vector<double> moduli;       // elementwise: per padded element (i+1) + (j+1)·(nx+2)
  ElementMatrix unit{};             // elementwise: K_e for E = 1
  std::vector<double> stencil;      // otherwise: kStencil per node i + j·(nx+1)
  std::vector<std::uint8_t> fixed;  // per DOF
  std::vector<double> free_mask;    // per padded DOF: 1 free, 0 fixed or ghost
  std::vector<double> inv_diag;     // per padded DOF: 1/A_dd, 0 fixed or ghost
  std::vector<double> b, x, d;      // right-hand side, iterate, Chebyshev direction (padded)
  double theta = 1.0, delta = 0.5;  // Chebyshev interval [θ − δ, θ + δ]

  int real_nodes() const { return (nx + 1) * (ny + 1); }
  int dof_count() const { return 2 * real_nodes(); }
  int padded(int i, int j) const { return (i + 1) + (j + 1) * px; }  // padded node index
};

Level make_level(int nx, int ny) {
  Level level;
  level.nx = nx;
  level.ny = ny;
  level.px = nx + 3;
  level.padded_dofs = 2 * static_cast<std::size_t>(nx + 3) * static_cast<std::size_t>(ny + 3);
  level.fixed.assign(static_cast<std::size_t>(level.dof_count()), 0);
  level.free_mask.assign(level.padded_dofs, 0.0);
  level.inv_diag.assign(level.padded_dofs, 0.0);
  level.b.assign(level.padded_dofs, 0.0);
  level.x.assign(level.padded_dofs, 0.0);
  level.d.assign(level.padded_dofs, 0.0);
  return level;
}

// ---- Operators: y = A u at one node (i, j), padded index p; u is 0 at fixed and ghost DOFs.

struct StencilOperator {
  const double* stencil;
  int nodes_x, px;
  void row(int i, int j, int p, const double* u, double& yx, double& yy) const {
    const double* s = stencil + static_cast<std::size_t>(i + j * nodes_x) * kStencil;
    double ax = 0.0, ay = 0.0;
    for (int dy = -1; dy <= 1; ++dy) {
      const double* v = u + 2 * (p + dy * px - 1);
      const double* blocks = s + block_offset(-1, dy);
      for (int t = 0; t < 3; ++t) {
        ax += blocks[4 * t] * v[2 * t] + blocks[4 * t + 1] * v[2 * t + 1];
        ay += blocks[4 * t + 2] * v[2 * t] + blocks[4 * t + 3] * v[2 * t + 1];
      }
    }
    yx = ax;
    yy = ay;
  }
};

// K from the element matrices E_e·K_unit of the four elements around the node. The rows of
// fixed DOFs are not zeroed here (callers mask them).
struct ElementOperator {
  const double* moduli;
  const double* k;  // unit element matrix, row-major 8×8
  int ex, px;
  // (tx, ty) += K_unit rows of local corner a times u at local corner b.
  static void add(const double* k, int a, int b, const double* v, double& tx, double& ty) {
    const double* r0 = k + 16 * a + 2 * b;
    tx += r0[0] * v[0] + r0[1] * v[1];
    ty += r0[8] * v[0] + r0[9] * v[1];
  }
  void row(int i, int j, int p, const double* u, double& yx, double& yy) const {
    const int e = (i + 1) + (j + 1) * ex;  // padded element (i, j): north-east of the node
    const double* s = u + 2 * (p - px);    // node (i, j−1)
    const double* m = u + 2 * p;           // node (i, j)
    const double* n = u + 2 * (p + px);    // node (i, j+1)
    // Corners 0..3 of an element: lower left, lower right, upper right, upper left.
    double sx = 0, sy = 0;  // south-west element, node = corner 2
    add(k, 2, 0, s - 2, sx, sy);
    add(k, 2, 1, s, sx, sy);
    add(k, 2, 2, m, sx, sy);
    add(k, 2, 3, m - 2, sx, sy);
    double tx = 0, ty = 0;  // south-east element, node = corner 3
    add(k, 3, 0, s, tx, ty);
    add(k, 3, 1, s + 2, tx, ty);
    add(k, 3, 2, m + 2, tx, ty);
    add(k, 3, 3, m, tx, ty);
    double nx = 0, ny = 0;  // north-east element, node = corner 0
    add(k, 0, 0, m, nx, ny);
    add(k, 0, 1, m + 2, nx, ny);
    add(k, 0, 2, n + 2, nx, ny);
    add(k, 0, 3, n, nx, ny);
    double wx = 0, wy = 0;  // north-west element, node = corner 1
    add(k, 1, 0, m - 2, wx, wy);
    add(k, 1, 1, m, wx, wy);
    add(k, 1, 2, n, wx, wy);
    add(k, 1, 3, n - 2, wx, wy);
    const double esw = moduli[e - ex - 1], ese = moduli[e - ex], ene = moduli[e],
                 enw = moduli[e - 1];
    yx = esw * sx + ese * tx + ene * nx + enw * wx;
    yy = esw * sy + ese * ty + ene * ny + enw * wy;
  }
};

template <class F>
void with_operator(const Level& level, F&& f) {
  if (level.elementwise) {
    f(ElementOperator{level.moduli.data(), level.unit.data(), level.nx + 2, level.px});
  } else {
    f(StencilOperator{level.stencil.data(), level.nx + 1, level.px});
  }
}

// 2×2 block of A between node (i, j) and node (i+dx, j+dy), fixed rows and columns zeroed.
void operator_block(const Level& level, int i, int j, int dx, int dy, double out[4]) {
  out[0] = out[1] = out[2] = out[3] = 0.0;
  const int mi = i + dx, mj = j + dy;
  if (mi < 0 || mj < 0 || mi > level.nx || mj > level.ny) return;
  if (level.elementwise) {
    constexpr int kCorner[2][2] = {{0, 3}, {1, 2}};  // [x offset][y offset] in the element
    for (int ej = std::max(j, mj) - 1; ej <= std::min(j, mj); ++ej) {
      for (int ei = std::max(i, mi) - 1; ei <= std::min(i, mi); ++ei) {
        if (ei < 0 || ej < 0 || ei >= level.nx || ej >= level.ny) continue;
        const double e = level.moduli[(ei + 1) + (ej + 1) * (level.nx + 2)];
        const int a = kCorner[i - ei][j - ej], b = kCorner[mi - ei][mj - ej];
        for (int r = 0; r < 2; ++r) {
          for (int c = 0; c < 2; ++c) out[2 * r + c] += e * level.unit[(2 * a + r) * 8 + 2 * b + c];
        }
      }
    }
  } else {
    const double* s = &level.stencil[static_cast<std::size_t>(i + j * (level.nx + 1)) * kStencil] +
                      block_offset(dx, dy);
    std::copy(s, s + 4, out);
  }
  const int n = i + j * (level.nx + 1), m = mi + mj * (level.nx + 1);
  for (int r = 0; r < 2; ++r) {
    for (int c = 0; c < 2; ++c) {
      if (level.fixed[2 * n + r] || level.fixed[2 * m + c]) out[2 * r + c] = 0.0;
    }
  }
}

// Masks and inverse diagonal from the fixed DOFs and the operator.
void finish_level(Level& level) {
  for (int j = 0; j <= level.ny; ++j) {
    for (int i = 0; i <= level.nx; ++i) {
      double block[4];
      operator_block(level, i, j, 0, 0, block);
      for (int r = 0; r < 2; ++r) {
        const std::size_t pd = 2 * static_cast<std::size_t>(level.padded(i, j)) + r;
        if (level.fixed[2 * (i + j * (level.nx + 1)) + r]) continue;
        const double diagonal = block[3 * r];
        if (!(diagonal > 0.0)) {
          throw std::invalid_argument("multigrid: a free DOF without stiffness (modulus ≤ 0?)");
        }
        level.free_mask[pd] = 1.0;
        level.inv_diag[pd] = 1.0 / diagonal;
      }
    }
  }
}

// ---- Kernels over the real nodes of a level.

// y ← A u, 0 at fixed DOFs.
void apply(const Level& level, const double* u, double* y) {
  with_operator(level, [&](const auto& op) {
    const double* mask = level.free_mask.data();
    for (int j = 0; j <= level.ny; ++j) {
      int p = level.padded(0, j);
      for (int i = 0; i <= level.nx; ++i, ++p) {
        double ax, ay;
        op.row(i, j, p, u, ax, ay);
        y[2 * p] = mask[2 * p] * ax;
        y[2 * p + 1] = mask[2 * p + 1] * ay;
      }
    }
  });
}

// One Chebyshev step: d ← α·d + β·D⁻¹(b − A x), then x ← x + d. x is updated one node row
// behind, once no later row needs its old values.
void chebyshev_step(Level& level, const double* b, double* x, double alpha, double beta) {
  with_operator(level, [&](const auto& op) {
    const double* inv = level.inv_diag.data();
    double* d = level.d.data();
    const int row_dofs = 2 * (level.nx + 1);
    auto update_row = [&](int j) {
      const int q = 2 * level.padded(0, j);
      for (int k = q; k < q + row_dofs; ++k) x[k] += d[k];
    };
    for (int j = 0; j <= level.ny; ++j) {
      int p = level.padded(0, j);
      for (int i = 0; i <= level.nx; ++i, ++p) {
        double ax, ay;
        op.row(i, j, p, x, ax, ay);
        d[2 * p] = alpha * d[2 * p] + beta * inv[2 * p] * (b[2 * p] - ax);
        d[2 * p + 1] = alpha * d[2 * p + 1] + beta * inv[2 * p + 1] * (b[2 * p + 1] - ay);
      }
      if (j > 0) update_row(j - 1);
    }
    update_row(level.ny);
  });
}

// Degree-2 Chebyshev smoothing of A x = b; x = 0 on entry when `zero_start`.
void smooth(Level& level, const double* b, double* x, bool zero_start) {
  const double sigma = level.theta / level.delta;
  if (zero_start) {
    const double* inv = level.inv_diag.data();
    double* d = level.d.data();
    const double scale = 1.0 / level.theta;
    for (std::size_t k = 0; k < level.padded_dofs; ++k) x[k] = d[k] = scale * inv[k] * b[k];
  } else {
    chebyshev_step(level, b, x, 0.0, 1.0 / level.theta);
  }
  const double rho0 = 1.0 / sigma;
  const double rho1 = 1.0 / (2.0 * sigma - rho0);
  chebyshev_step(level, b, x, rho1 * rho0, 2.0 * rho1 / level.delta);
}

// coarse.b ← Pᵀ (b − A x) of the fine level.
void restrict_residual(const Level& fine, const Coarsening1D& cx, const Coarsening1D& cy,
                       const double* b, const double* x, Level& coarse) {
  std::fill(coarse.b.begin(), coarse.b.end(), 0.0);
  double* bc = coarse.b.data();
  with_operator(fine, [&](const auto& op) {
    const double* mask = fine.free_mask.data();
    for (int j = 0; j <= fine.ny; ++j) {
      int p = fine.padded(0, j);
      const int jl = cy.lo[j], jh = cy.hi[j];
      const double wjl = cy.wlo[j], wjh = cy.whi[j];
      for (int i = 0; i <= fine.nx; ++i, ++p) {
        double ax, ay;
        op.row(i, j, p, x, ax, ay);
        const double rx = mask[2 * p] * (b[2 * p] - ax);
        const double ry = mask[2 * p + 1] * (b[2 * p + 1] - ay);
        const int il = cx.lo[i], ih = cx.hi[i];
        const double wil = cx.wlo[i], wih = cx.whi[i];
        const int q00 = 2 * coarse.padded(il, jl), q10 = 2 * coarse.padded(ih, jl);
        const int q01 = 2 * coarse.padded(il, jh), q11 = 2 * coarse.padded(ih, jh);
        bc[q00] += wil * wjl * rx;
        bc[q00 + 1] += wil * wjl * ry;
        bc[q10] += wih * wjl * rx;
        bc[q10 + 1] += wih * wjl * ry;
        bc[q01] += wil * wjh * rx;
        bc[q01 + 1] += wil * wjh * ry;
        bc[q11] += wih * wjh * rx;
        bc[q11 + 1] += wih * wjh * ry;
      }
    }
  });
  const double* cmask = coarse.free_mask.data();
  for (std::size_t k = 0; k < coarse.padded_dofs; ++k) bc[k] *= cmask[k];
}

// x ← x + P coarse.x on the fine level.
void prolongate_add(const Level& coarse, const Coarsening1D& cx, const Coarsening1D& cy,
                    const Level& fine, double* x) {
  const double* xc = coarse.x.data();
  const double* mask = fine.free_mask.data();
  for (int j = 0; j <= fine.ny; ++j) {
    int p = fine.padded(0, j);
    const int jl = cy.lo[j], jh = cy.hi[j];
    const double wjl = cy.wlo[j], wjh = cy.whi[j];
    for (int i = 0; i <= fine.nx; ++i, ++p) {
      const int il = cx.lo[i], ih = cx.hi[i];
      const double wil = cx.wlo[i], wih = cx.whi[i];
      const int q00 = 2 * coarse.padded(il, jl), q10 = 2 * coarse.padded(ih, jl);
      const int q01 = 2 * coarse.padded(il, jh), q11 = 2 * coarse.padded(ih, jh);
      for (int c = 0; c < 2; ++c) {
        const double v = wjl * (wil * xc[q00 + c] + wih * xc[q10 + c]) +
                         wjh * (wil * xc[q01 + c] + wih * xc[q11 + c]);
        x[2 * p + c] += mask[2 * p + c] * v;
      }
    }
  }
}

// ---- Setup.

// Galerkin coarse level: fixed DOFs by the nearest-node rule, A_c = Pᵀ A P.
Level coarsen(const Level& fine, const Coarsening1D& cx, const Coarsening1D& cy) {
  Level coarse = make_level(cx.coarse_elements, cy.coarse_elements);
  coarse.stencil.assign(static_cast<std::size_t>(coarse.real_nodes()) * kStencil, 0.0);
  const int fnx = fine.nx + 1, cnx = coarse.nx + 1;
  for (int j = 0; j <= fine.ny; ++j) {
    for (int i = 0; i <= fine.nx; ++i) {
      const int n = i + j * fnx, nc = cx.lo[i] + cy.lo[j] * cnx;
      for (int r = 0; r < 2; ++r) {
        if (fine.fixed[2 * n + r]) coarse.fixed[2 * nc + r] = 1;
      }
    }
  }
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
            const int ci = pi[a & 1], cj = pj[a >> 1];
            double* s = &coarse.stencil[static_cast<std::size_t>(ci + cj * cnx) * kStencil];
            for (int bq = 0; bq < 4; ++bq) {
              const double w = wa * vi[bq & 1] * vj[bq >> 1];
              if (w == 0.0) continue;
              const int ox = qi[bq & 1] - ci, oy = qj[bq >> 1] - cj;
              if (ox < -1 || ox > 1 || oy < -1 || oy > 1) {
                throw std::logic_error("multigrid: Galerkin product left the 9-node stencil");
              }
              double* target = s + block_offset(ox, oy);
              for (int k = 0; k < 4; ++k) target[k] += w * block[k];
            }
          }
        }
      }
    }
  }
  // Columns of fixed coarse DOFs (P has zero columns there) and their rows.
  for (int j = 0; j <= coarse.ny; ++j) {
    for (int i = 0; i <= coarse.nx; ++i) {
      double* s = &coarse.stencil[static_cast<std::size_t>(i + j * cnx) * kStencil];
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int mi = i + dx, mj = j + dy;
          const bool inside = mi >= 0 && mj >= 0 && mi <= coarse.nx && mj <= coarse.ny;
          const int n = i + j * cnx, m = mi + mj * cnx;
          double* block = s + block_offset(dx, dy);
          for (int r = 0; r < 2; ++r) {
            for (int c = 0; c < 2; ++c) {
              if (!inside || coarse.fixed[2 * n + r] || coarse.fixed[2 * m + c]) {
                block[2 * r + c] = 0.0;
              }
            }
          }
        }
      }
    }
  }
  finish_level(coarse);
  return coarse;
}

double dot(std::size_t n, const double* a, const double* b) {
  double s = 0.0;
  for (std::size_t k = 0; k < n; ++k) s += a[k] * b[k];
  return s;
}

// Chebyshev interval from λ_max(D⁻¹A), estimated by the Rayleigh quotient vᵀAv / vᵀDv after
// power iterations. Uses level.b and level.x as work space.
void estimate_smoothing_interval(Level& level) {
  std::vector<double>& v = level.x;
  std::vector<double>& w = level.b;
  std::uint64_t state = 0x9E3779B97F4A7C15ull;
  for (std::size_t k = 0; k < level.padded_dofs; ++k) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    const double random = static_cast<double>(state >> 11) * 0x1.0p-53;  // [0, 1)
    v[k] = level.free_mask[k] * (random - 0.5);
  }
  double lambda = 1.0;
  for (int it = 0; it < kPowerIterations; ++it) {
    apply(level, v.data(), w.data());
    double vav = 0.0, vdv = 0.0, norm = 0.0;
    for (std::size_t k = 0; k < level.padded_dofs; ++k) {
      if (level.free_mask[k] == 0.0) continue;
      vav += v[k] * w[k];
      vdv += v[k] * v[k] / level.inv_diag[k];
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
            double block[4];
            operator_block(level, i, j, dx, dy, block);
            if (i + dx < 0 || j + dy < 0 || i + dx > nx_ || j + dy > ny_) continue;
            for (int r = 0; r < 2; ++r) {
              for (int c = 0; c < 2; ++c) {
                const int row = index(i, j, r), col = index(i + dx, j + dy, c);
                if (col <= row)
                  l_[static_cast<std::size_t>(row) * width + (row - col)] = block[2 * r + c];
              }
            }
          }
        }
        for (int r = 0; r < 2; ++r) {
          const int row = index(i, j, r);
          if (level.fixed[2 * (i + j * (nx_ + 1)) + r])
            l_[static_cast<std::size_t>(row) * width] = 1.0;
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

  // x ← A⁻¹ b (padded vectors of the coarsest level).
  void solve(const Level& level, const double* b, double* x) {
    const std::size_t width = static_cast<std::size_t>(band_) + 1;
    double* y = work_.data();
    for (int j = 0; j <= ny_; ++j) {
      for (int i = 0; i <= nx_; ++i) {
        for (int r = 0; r < 2; ++r) y[index(i, j, r)] = b[2 * level.padded(i, j) + r];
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
          const std::size_t pd = 2 * static_cast<std::size_t>(level.padded(i, j)) + r;
          x[pd] = level.free_mask[pd] * y[index(i, j, r)];
        }
      }
    }
  }

 private:
  int index(int i, int j, int r) const {
    return 2 * (transposed_ ? j + i * (ny_ + 1) : i + j * (nx_ + 1)) + r;
  }
  int nx_ = 0, ny_ = 0, n_ = 0, band_ = 0;
  bool transposed_ = false;
  std::vector<double> l_;  // row i: L_i,i−k at k = 0..band
  std::vector<double> work_;
};

class MultigridSolver final : public LinearSolver {
 public:
  explicit MultigridSolver(const IterativeSolverParams& params) : params_(params) {}
  std::string_view name() const override { return "multigrid"; }

  void setup(const ElasticProblem& problem) override {
    const StructuredMesh& mesh = problem.mesh;
    if (mesh.nx < 1 || mesh.ny < 1) throw std::invalid_argument("multigrid: empty mesh");
    if (problem.youngs_modulus.size() != static_cast<std::size_t>(mesh.element_count()) ||
        problem.fixed.size() != static_cast<std::size_t>(mesh.dof_count())) {
      throw std::invalid_argument("multigrid: moduli or fixed DOFs do not match the mesh");
    }
    levels_.clear();
    transfers_.clear();
    {
      Level fine = make_level(mesh.nx, mesh.ny);
      fine.fixed = problem.fixed;
      fine.elementwise = true;
      fine.unit = unit_element_stiffness(problem.poisson_ratio);
      fine.moduli.assign(static_cast<std::size_t>(mesh.nx + 2) * (mesh.ny + 2), 0.0);
      for (int j = 0; j < mesh.ny; ++j) {
        for (int i = 0; i < mesh.nx; ++i) {
          fine.moduli[(i + 1) + (j + 1) * (mesh.nx + 2)] = problem.youngs_modulus[i + j * mesh.nx];
        }
      }
      finish_level(fine);
      levels_.push_back(std::move(fine));
    }
    while (levels_.back().dof_count() > kCoarsestMaxDofs &&
           (levels_.back().nx > 1 || levels_.back().ny > 1)) {
      transfers_.push_back({Coarsening1D(levels_.back().nx), Coarsening1D(levels_.back().ny)});
      Level coarse = coarsen(levels_.back(), transfers_.back().x, transfers_.back().y);
      levels_.push_back(std::move(coarse));
    }
    for (std::size_t l = 0; l + 1 < levels_.size(); ++l) estimate_smoothing_interval(levels_[l]);
    coarsest_.factor(levels_.back());
    const std::size_t n = levels_.front().padded_dofs;
    r_.assign(n, 0.0);
    z_.assign(n, 0.0);
    p_.assign(n, 0.0);
    q_.assign(n, 0.0);
  }

  SolveReport solve(std::span<const double> load, std::span<double> displacement) override {
    const auto start = std::chrono::steady_clock::now();
    if (levels_.empty()) throw std::logic_error("multigrid: solve() before setup()");
    Level& fine = levels_.front();
    if (load.size() != static_cast<std::size_t>(fine.dof_count()) ||
        displacement.size() != load.size()) {
      throw std::invalid_argument("multigrid: load or displacement size does not match the mesh");
    }
    // Level 0's b and x hold the load and the solution.
    const double* mask = fine.free_mask.data();
    for (int j = 0; j <= fine.ny; ++j) {
      for (int i = 0; i <= fine.nx; ++i) {
        const std::size_t d = 2 * static_cast<std::size_t>(i + j * (fine.nx + 1));
        const std::size_t pd = 2 * static_cast<std::size_t>(fine.padded(i, j));
        for (int c = 0; c < 2; ++c) {
          fine.b[pd + c] = mask[pd + c] * load[d + c];
          fine.x[pd + c] = mask[pd + c] * displacement[d + c];
        }
      }
    }
    SolveReport report;
    const double load_norm = std::sqrt(dot(fine.padded_dofs, fine.b.data(), fine.b.data()));
    if (load_norm == 0.0) {
      std::fill(fine.x.begin(), fine.x.end(), 0.0);
    } else {
      report = conjugate_gradients(load_norm);
    }
    for (int j = 0; j <= fine.ny; ++j) {
      for (int i = 0; i <= fine.nx; ++i) {
        const std::size_t d = 2 * static_cast<std::size_t>(i + j * (fine.nx + 1));
        const std::size_t pd = 2 * static_cast<std::size_t>(fine.padded(i, j));
        displacement[d] = fine.x[pd];
        displacement[d + 1] = fine.x[pd + 1];
      }
    }
    report.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return report;
  }

 private:
  struct Transfer {
    Coarsening1D x, y;
  };

  // r ← b − A x on level 0 (0 at fixed DOFs); returns ‖r‖₂.
  double true_residual() {
    const Level& fine = levels_.front();
    apply(fine, fine.x.data(), r_.data());
    double norm2 = 0.0;
    for (std::size_t k = 0; k < fine.padded_dofs; ++k) {
      r_[k] = fine.free_mask[k] * fine.b[k] - r_[k];
      norm2 += r_[k] * r_[k];
    }
    return std::sqrt(norm2);
  }

  SolveReport conjugate_gradients(double load_norm) {
    Level& fine = levels_.front();
    const std::size_t n = fine.padded_dofs;
    double* x = fine.x.data();
    double* r = r_.data();
    double* z = z_.data();
    double* p = p_.data();
    double* q = q_.data();
    const double tolerance = params_.tolerance * load_norm;
    SolveReport report;
    double residual = true_residual();
    bool restart = true;  // p ← z (first iteration, or after replacing r by the true residual)
    double rz = 0.0;
    while (residual > tolerance && report.iterations < params_.max_iterations) {
      vcycle(0, r, z);
      const double rz_next = dot(n, r, z);
      const double beta = restart ? 0.0 : rz_next / rz;
      rz = rz_next;
      restart = false;
      for (std::size_t k = 0; k < n; ++k) p[k] = z[k] + beta * p[k];
      apply(fine, p, q);
      const double pq = dot(n, p, q);
      if (!(pq > 0.0) || !(rz > 0.0)) break;  // breakdown: nothing left to gain
      const double alpha = rz / pq;
      double norm2 = 0.0;
      for (std::size_t k = 0; k < n; ++k) {
        x[k] += alpha * p[k];
        r[k] -= alpha * q[k];
        norm2 += r[k] * r[k];
      }
      ++report.iterations;
      residual = std::sqrt(norm2);
      if (residual <= tolerance) {
        // Confirm with the true residual; go on from it (restarted) if rounding drifted.
        residual = true_residual();
        restart = true;
      }
    }
    report.relative_residual = (restart ? residual : true_residual()) / load_norm;
    return report;
  }

  // x ≈ A⁻¹ b on level l by one V-cycle from x = 0 (padded vectors of that level).
  void vcycle(std::size_t l, const double* b, double* x) {
    Level& level = levels_[l];
    if (l + 1 == levels_.size()) {
      coarsest_.solve(level, b, x);
      return;
    }
    Level& coarse = levels_[l + 1];
    const Transfer& transfer = transfers_[l];
    smooth(level, b, x, true);
    restrict_residual(level, transfer.x, transfer.y, b, x, coarse);
    vcycle(l + 1, coarse.b.data(), coarse.x.data());
    prolongate_add(coarse, transfer.x, transfer.y, level, x);
    smooth(level, b, x, false);
  }

  IterativeSolverParams params_;
  std::vector<Level> levels_;
  std::vector<Transfer> transfers_;
  BandedCholesky coarsest_;
  std::vector<double> r_, z_, p_, q_;
};

}  // namespace

std::unique_ptr<LinearSolver> make_multigrid_solver(const IterativeSolverParams& params) {
  return std::make_unique<MultigridSolver>(params);
}

}  // namespace cellmatrix
