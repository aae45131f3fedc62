// Conjugate gradients preconditioned by one V-cycle of a geometric multigrid on the structured
// grid (linear_solver.hpp).
//
// Levels. Level 0 is the mesh itself; level l+1 coarsens level l by 2 in each direction: its
// nodes sit at the fine nodes 0, 2, 4, … and always at the last fine node, so an odd number of
// elements leaves one coarse element of width 1 at the end (ceil(n/2) coarse elements; the
// border stays the border). Coarsening stops once a level has ≤ 2000 DOFs.
//
// Operators. Level 0 applies K matrix-free from the per-element moduli (8 bytes per element,
// no stored matrix), with the element matrix split exactly into its one-point part and its
// hourglass part (ElementOperator). Coarse levels are Galerkin products A_c = Pᵀ A P, 9-node
// stencils (the 18 couplings of each DOF row) because every fine node interpolates from
// adjacent coarse nodes, stored symmetric: 19 values per node. Galerkin coarse operators
// follow moduli jumps and gradients without any averaging rule and make the two-grid
// correction an A-orthogonal projection.
//
// Fixed DOFs. In the multigrid the operator of a level has the rows and columns of its fixed
// DOFs removed (zero) and every vector keeps 0 there. A coarse DOF is fixed where the fine DOF
// at the same node is fixed (a fixed border stays the fixed border). Prolongation P is
// bilinear interpolation with the rows of fixed fine DOFs and the columns of fixed coarse DOFs
// zeroed; restriction is exactly Pᵀ. A free coarse DOF interpolates at least onto the free
// fine DOF at its node, so every coarse operator stays positive definite, also for a body held
// only by a few pinned DOFs that fall between coarse nodes (their effect then reaches the
// coarse grids through P). For such bodies (≤ 64 fixed DOFs) the preconditioner adds a
// balancing correction with the three rigid-body modes (RigidModeDeflation below).
//
// Smoother: Chebyshev polynomial of degree 2 in D⁻¹A (D = diag A) on [λ/8, λ], λ = 1.1 × a
// Rayleigh-quotient estimate of λ_max(D⁻¹A) after 20 power iterations at setup; the same
// polynomial before and after the coarse correction (2 + 2 steps), so the V-cycle is a
// symmetric positive definite preconditioner. Coarsest level: banded Cholesky factor (DOFs
// numbered along the shorter side first), computed at setup.
//
// Layout. Vectors hold an x plane and a y plane of nodes padded with a ring of ghost nodes
// kept at 0 (level 0's moduli likewise with ghost elements of modulus 0; coarse stencils one
// such plane per coefficient), so that the loops along a node row have unit stride, need no
// branches and vectorise. solve() allocates nothing; everything runs on one thread.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "cellmatrix/core/preconditioned_cg.hpp"
#include "cellmatrix/substrate/linear_solver.hpp"

namespace cellmatrix {
namespace {

constexpr int kCoarsestMaxDofs = 2000;
constexpr int kSmoothingSteps = 2;
constexpr double kSmoothingRange = 8.0;
constexpr double kEigenSafety = 1.1;
constexpr int kPowerIterations = 20;

// Coarse stencils, stored symmetric: the 2×2 block of a node with itself (xx, xy = yx, yy)
// and its blocks with the four forward neighbours at offsets kForward (full 2×2, row r = this
// node's component, column c = the neighbour's); the blocks with the four backward neighbours
// are the transposed forward blocks of those neighbours. 19 planes in the padded node layout.
constexpr int kForward[4][2] = {{1, 0}, {-1, 1}, {0, 1}, {1, 1}};
constexpr int kSelfXX = 0, kSelfXY = 1, kSelfYY = 2;
constexpr int kStencilPlanes = 19;
constexpr int forward_plane(int f, int r, int c) {
  return 3 + 4 * f + 2 * r + c;
}
// Index f of a forward offset, or −1.
constexpr int forward_index(int dx, int dy) {
  for (int f = 0; f < 4; ++f) {
    if (kForward[f][0] == dx && kForward[f][1] == dy) return f;
  }
  return -1;
}

// 1D coarsening of n elements (nodes 0..n): fine node i interpolates from coarse nodes lo[i]
// and hi[i] with weights wlo[i] and whi[i] (hi = lo and whi = 0 where i is a coarse node).
// Coarse node I sits at fine node at[I] and gathers from at[I] − 1 and at[I] + 1 with weights
// left[I] and right[I].
struct Coarsening1D {
  int coarse_elements = 0;
  std::vector<int> lo, hi, at;
  std::vector<double> wlo, whi, left, right;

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
    const std::size_t coarse_nodes = static_cast<std::size_t>(coarse_elements) + 1;
    at.resize(coarse_nodes);
    left.assign(coarse_nodes, 0.0);
    right.assign(coarse_nodes, 0.0);
    auto weight = [&](int i, int coarse) {
      if (i < 0 || i > n) return 0.0;
      return (lo[i] == coarse ? wlo[i] : 0.0) + (hi[i] == coarse && hi[i] != lo[i] ? whi[i] : 0.0);
    };
    for (int c = 0; c <= coarse_elements; ++c) {
      at[c] = std::min(2 * c, n);
      left[c] = weight(at[c] - 1, c);
      right[c] = weight(at[c] + 1, c);
    }
  }
};

// Element quantities of one element row of level 0, element i at index i + 1 (indices 0 and
// nx + 1: ghosts at 0). See ElementOperator.
struct ElementRow {
  std::vector<double> a, b, t, hx, hy;
  void resize(int nx) {
    for (auto* v : {&a, &b, &t, &hx, &hy}) v->assign(static_cast<std::size_t>(nx) + 2, 0.0);
  }
};

struct Level {
  int nx = 0, ny = 0;               // elements
  int px = 0;                       // padded nodes per row (nx + 3)
  std::size_t plane = 0;            // padded nodes: px · (ny + 3)
  std::size_t padded_dofs = 0;      // 2 · plane: x plane, then y plane
  bool elementwise = false;         // level 0 of a multilevel hierarchy
  std::vector<double> moduli;       // elementwise: per padded element (i+1) + (j+1)·(nx+2)
  ElementMatrix unit{};             // elementwise: K_e for E = 1
  double poisson = 0.0;             // elementwise
  std::vector<double> stencil;      // otherwise: kStencilPlanes padded planes
  std::vector<std::uint8_t> fixed;  // per DOF 2·(i + j·(nx+1)) + component
  std::vector<double> free_mask;    // padded: 1 free, 0 fixed or ghost
  std::vector<double> inv_diag;     // padded: 1/A_dd, 0 fixed or ghost
  std::vector<double> b, x, d;      // right-hand side, iterate, Chebyshev direction (padded)
  double theta = 1.0, delta = 0.5;  // Chebyshev interval [θ − δ, θ + δ]
  // Scratch: A u along one node row; element rows (elementwise; [2] stays 0).
  std::vector<double> row_x, row_y;
  ElementRow element_rows[3];

  int real_nodes() const { return (nx + 1) * (ny + 1); }
  int dof_count() const { return 2 * real_nodes(); }
  int node(int i, int j) const { return i + j * (nx + 1); }
  int padded(int i, int j) const { return (i + 1) + (j + 1) * px; }
  std::size_t index(int i, int j, int component) const {
    return component * plane + static_cast<std::size_t>(padded(i, j));
  }
  bool is_fixed(int i, int j, int component) const {
    return fixed[2 * static_cast<std::size_t>(node(i, j)) + component] != 0;
  }
  double* stencil_plane(int k) { return &stencil[static_cast<std::size_t>(k) * plane]; }
  const double* stencil_plane(int k) const { return &stencil[static_cast<std::size_t>(k) * plane]; }
};

Level make_level(int nx, int ny) {
  Level level;
  level.nx = nx;
  level.ny = ny;
  level.px = nx + 3;
  level.plane = static_cast<std::size_t>(nx + 3) * static_cast<std::size_t>(ny + 3);
  level.padded_dofs = 2 * level.plane;
  level.fixed.assign(static_cast<std::size_t>(level.dof_count()), 0);
  level.free_mask.assign(level.padded_dofs, 0.0);
  level.inv_diag.assign(level.padded_dofs, 0.0);
  level.b.assign(level.padded_dofs, 0.0);
  level.x.assign(level.padded_dofs, 0.0);
  level.d.assign(level.padded_dofs, 0.0);
  level.row_x.assign(static_cast<std::size_t>(nx) + 1, 0.0);
  level.row_y.assign(static_cast<std::size_t>(nx) + 1, 0.0);
  return level;
}

// ---- Operators. row(j, u, out_x, out_y): A u at the nodes of row j, called for j = 0, 1, …,
// ny in this order; u is 0 at fixed and ghost DOFs.

struct StencilOperator {
  const Level& level;
  void row(int j, const double* u, double* out_x, double* out_y) const {
    const int n = level.nx + 1;
    const int p = level.padded(0, j);
    const double* ux = u + p;
    const double* uy = ux + level.plane;
    auto plane = [&](int k) { return level.stencil_plane(k) + p; };
    std::fill(out_x, out_x + n, 0.0);
    std::fill(out_y, out_y + n, 0.0);
    accumulate(n, plane(kSelfXX), plane(kSelfXY), plane(kSelfXY), plane(kSelfYY), ux, uy, out_x,
               out_y);
    for (int f = 0; f < 4; ++f) {
      const int offset = kForward[f][0] + kForward[f][1] * level.px;
      const double *fxx = plane(forward_plane(f, 0, 0)), *fxy = plane(forward_plane(f, 0, 1));
      const double *fyx = plane(forward_plane(f, 1, 0)), *fyy = plane(forward_plane(f, 1, 1));
      accumulate(n, fxx, fxy, fyx, fyy, ux + offset, uy + offset, out_x, out_y);
      // Backward neighbour: the transposed forward block stored at that neighbour.
      accumulate(n, fxx - offset, fyx - offset, fxy - offset, fyy - offset, ux - offset,
                 uy - offset, out_x, out_y);
    }
  }
  // (out_x, out_y) += [[a, b], [c, d]] · (ux, uy) along a row; restrict lets the loop
  // vectorise (too many pointers for run-time alias checks).
  static void accumulate(int n, const double* __restrict a, const double* __restrict b,
                         const double* __restrict c, const double* __restrict d,
                         const double* __restrict ux, const double* __restrict uy,
                         double* __restrict out_x, double* __restrict out_y) {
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
class ElementOperator {
 public:
  explicit ElementOperator(Level& level) : level_(level) {
    const double nu = level.poisson, c = 1.0 / (1.0 - nu * nu);
    nu_ = nu;
    ca_ = 0.25 * c;
    ct_ = 0.125 * c * (1.0 - nu);
    ch_ = c * (3.0 - nu) / 24.0;
  }

  void row(int j, const double* u, double* out_x, double* out_y) {
    ElementRow* rows = level_.element_rows;
    below_ = j == 0 ? &rows[2] : above_;
    above_ = j == level_.ny ? &rows[2] : (below_ == &rows[0] ? &rows[1] : &rows[0]);
    if (j < level_.ny) element_row(j, u, *above_);
    gather(level_.nx + 1, *below_, *above_, out_x, out_y);
  }

 private:
  void element_row(int j, const double* u, ElementRow& out) const {
    const double* lower = u + level_.padded(0, j);      // corners 0 (i) and 1 (i + 1)
    const double* upper = u + level_.padded(0, j + 1);  // corners 3 (i) and 2 (i + 1)
    element_kernel(level_.nx, lower, lower + level_.plane, upper, upper + level_.plane,
                   &level_.moduli[1 + static_cast<std::size_t>(j + 1) * (level_.nx + 2)],
                   out.a.data() + 1, out.b.data() + 1, out.t.data() + 1, out.hx.data() + 1,
                   out.hy.data() + 1);
  }

  // The kernels take restrict pointers so that they vectorise (too many pointers for run-time
  // alias checks).
  void element_kernel(int n, const double* __restrict lx, const double* __restrict ly,
                      const double* __restrict ux, const double* __restrict uy,
                      const double* __restrict modulus, double* __restrict a, double* __restrict b,
                      double* __restrict t, double* __restrict hx, double* __restrict hy) const {
    const double nu = nu_, ca = ca_, ct = ct_, ch = ch_;
    for (int i = 0; i < n; ++i) {
      const double u0x = lx[i], u1x = lx[i + 1], u2x = ux[i + 1], u3x = ux[i];
      const double u0y = ly[i], u1y = ly[i + 1], u2y = uy[i + 1], u3y = uy[i];
      const double ax = u2x - u0x, bx = u1x - u3x, ay = u2y - u0y, by = u3y - u1y;
      const double exx = ax + bx, eyy = ay + by, gxy = (ax - bx) + (ay - by);  // 2ε, 2γ
      const double e = modulus[i];
      a[i] = e * ca * (exx + nu * eyy);
      b[i] = e * ca * (nu * exx + eyy);
      t[i] = e * ct * gxy;
      hx[i] = e * ch * ((u0x + u2x) - (u1x + u3x));
      hy[i] = e * ch * ((u0y + u2y) - (u1y + u3y));
    }
  }

  // Node i: south-west element i − 1 and south-east element i below (their corners 2, 3),
  // north-west i − 1 and north-east i above (corners 1, 0); element k sits at index k + 1.
  static void gather(int n, const ElementRow& below, const ElementRow& above,
                     double* __restrict out_x, double* __restrict out_y) {
    const double* __restrict sa = below.a.data();
    const double* __restrict sb = below.b.data();
    const double* __restrict st = below.t.data();
    const double* __restrict shx = below.hx.data();
    const double* __restrict shy = below.hy.data();
    const double* __restrict na = above.a.data();
    const double* __restrict nb = above.b.data();
    const double* __restrict nt = above.t.data();
    const double* __restrict nhx = above.hx.data();
    const double* __restrict nhy = above.hy.data();
    for (int i = 0; i < n; ++i) {
      const int w = i, e = i + 1;
      out_x[i] = (sa[w] - sa[e] - na[e] + na[w]) + (st[w] + st[e] - nt[e] - nt[w]) +
                 (shx[w] - shx[e] + nhx[e] - nhx[w]);
      out_y[i] = (sb[w] + sb[e] - nb[e] - nb[w]) + (st[w] - st[e] - nt[e] + nt[w]) +
                 (shy[w] - shy[e] + nhy[e] - nhy[w]);
    }
  }

  Level& level_;
  double nu_, ca_, ct_, ch_;
  ElementRow* below_ = nullptr;
  ElementRow* above_ = nullptr;
};

template <class F>
void with_operator(Level& level, F&& f) {
  if (level.elementwise) {
    ElementOperator op(level);
    f(op);
  } else {
    StencilOperator op{level};
    f(op);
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
void finish_level(Level& level) {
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
        level.free_mask[level.index(i, j, r)] = 1.0;
        level.inv_diag[level.index(i, j, r)] = 1.0 / diagonal;
      }
    }
  }
}

// ---- Kernels over the node rows of a level.

// y ← A u, 0 at fixed DOFs.
void apply(Level& level, const double* u, double* y) {
  with_operator(level, [&](auto& op) {
    const int n = level.nx + 1;
    double* rx = level.row_x.data();
    double* ry = level.row_y.data();
    for (int j = 0; j <= level.ny; ++j) {
      op.row(j, u, rx, ry);
      const std::size_t q = level.index(0, j, 0), qy = q + level.plane;
      const double* mx = level.free_mask.data() + q;
      const double* my = level.free_mask.data() + qy;
      for (int i = 0; i < n; ++i) {
        y[q + i] = mx[i] * rx[i];
        y[qy + i] = my[i] * ry[i];
      }
    }
  });
}

// p ← z + β·p and q ← A p (0 at fixed DOFs) in one sweep, p one node row ahead of q;
// returns pᵀq.
double update_and_apply(Level& level, const double* z, double beta, double* p, double* q) {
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

// One Chebyshev step: d ← α·d' + β·D⁻¹(b − A x), then x ← x + d, where d' (`previous`) is
// level.d or, right after a zero start, x itself. x is updated one node row behind, once no
// later row needs its old values.
void chebyshev_step(Level& level, const double* b, double* x, const double* previous, double alpha,
                    double beta) {
  with_operator(level, [&](auto& op) {
    const int n = level.nx + 1;
    double* rx = level.row_x.data();
    double* ry = level.row_y.data();
    const double* inv = level.inv_diag.data();
    double* d = level.d.data();
    auto update = [&](int j) {
      for (int c = 0; c < 2; ++c) {
        const std::size_t q = level.index(0, j, c);
        for (int i = 0; i < n; ++i) x[q + i] += d[q + i];
      }
    };
    for (int j = 0; j <= level.ny; ++j) {
      op.row(j, x, rx, ry);
      const std::size_t q = level.index(0, j, 0), qy = q + level.plane;
      for (int i = 0; i < n; ++i) {
        d[q + i] = alpha * previous[q + i] + beta * inv[q + i] * (b[q + i] - rx[i]);
        d[qy + i] = alpha * previous[qy + i] + beta * inv[qy + i] * (b[qy + i] - ry[i]);
      }
      if (j > 0) update(j - 1);
    }
    update(level.ny);
  });
}

// Chebyshev smoothing of A x = b (kSmoothingSteps steps); x = 0 on entry when `zero_start`.
void smooth(Level& level, const double* b, double* x, bool zero_start) {
  const double sigma = level.theta / level.delta;
  const double* previous = level.d.data();
  if (zero_start) {  // the first direction is D⁻¹b/θ: x holds it
    const double* inv = level.inv_diag.data();
    const double scale = 1.0 / level.theta;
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

// Interpolation between a level and the next coarser one, with scratch rows.
struct Transfer {
  Coarsening1D x, y;
  std::vector<double> fine_row;    // one component of a fine node row, ghosts at both ends
  std::vector<double> coarse_row;  // both components of a coarse node row
  Transfer(int nx, int ny)
      : x(nx),
        y(ny),
        fine_row(static_cast<std::size_t>(nx) + 3, 0.0),
        coarse_row(2 * (static_cast<std::size_t>(x.coarse_elements) + 1), 0.0) {}
};

// coarse.b ← Pᵀ (b − A x) of the fine level: per fine row, the residual is restricted along x
// and added to the one or two coarse rows the fine row interpolates from.
void restrict_residual(Level& fine, Transfer& transfer, const double* b, const double* x,
                       Level& coarse) {
  std::fill(coarse.b.begin(), coarse.b.end(), 0.0);
  double* bc = coarse.b.data();
  const Coarsening1D& cx = transfer.x;
  const Coarsening1D& cy = transfer.y;
  const int n = fine.nx + 1, m = coarse.nx + 1;
  double* residual = transfer.fine_row.data() + 1;  // residual[−1] and residual[n] stay 0
  double* restricted = transfer.coarse_row.data();
  with_operator(fine, [&](auto& op) {
    double* rows[2] = {fine.row_x.data(), fine.row_y.data()};
    for (int j = 0; j <= fine.ny; ++j) {
      op.row(j, x, rows[0], rows[1]);
      for (int c = 0; c < 2; ++c) {
        const std::size_t q = fine.index(0, j, c);
        const double* mask = fine.free_mask.data() + q;
        const double* row = rows[c];
        for (int i = 0; i < n; ++i) residual[i] = mask[i] * (b[q + i] - row[i]);
        double* rc = restricted + c * m;
        for (int k = 0; k < m; ++k) {
          const int at = cx.at[k];
          rc[k] = cx.left[k] * residual[at - 1] + residual[at] + cx.right[k] * residual[at + 1];
        }
      }
      for (int c = 0; c < 2; ++c) {
        const double* rc = restricted + c * m;
        double* lo = bc + coarse.index(0, cy.lo[j], c);
        const double wlo = cy.wlo[j];
        for (int k = 0; k < m; ++k) lo[k] += wlo * rc[k];
        if (cy.whi[j] != 0.0) {
          double* hi = bc + coarse.index(0, cy.hi[j], c);
          const double whi = cy.whi[j];
          for (int k = 0; k < m; ++k) hi[k] += whi * rc[k];
        }
      }
    }
  });
  const double* cmask = coarse.free_mask.data();
  for (std::size_t k = 0; k < coarse.padded_dofs; ++k) bc[k] *= cmask[k];
}

// x ← x + P coarse.x on the fine level: per fine row, interpolate along y into the scratch
// row, then along x.
void prolongate_add(const Level& coarse, Transfer& transfer, const Level& fine, double* x) {
  const double* xc = coarse.x.data();
  const Coarsening1D& cx = transfer.x;
  const Coarsening1D& cy = transfer.y;
  const int n = fine.nx + 1, m = coarse.nx + 1;
  double* rc = transfer.coarse_row.data();
  for (int j = 0; j <= fine.ny; ++j) {
    const double wlo = cy.wlo[j], whi = cy.whi[j];
    for (int c = 0; c < 2; ++c) {
      const double* lo = xc + coarse.index(0, cy.lo[j], c);
      const double* hi = xc + coarse.index(0, cy.hi[j], c);
      for (int k = 0; k < m; ++k) rc[k] = wlo * lo[k] + whi * hi[k];
      const std::size_t q = fine.index(0, j, c);
      const double* mask = fine.free_mask.data() + q;
      double* row = x + q;
      for (int i = 0; i < n; ++i) {
        row[i] += mask[i] * (cx.wlo[i] * rc[cx.lo[i]] + cx.whi[i] * rc[cx.hi[i]]);
      }
    }
  }
}

// ---- Setup.

// The split element operator must reproduce unit_element_stiffness: apply it to the unit
// vectors of a single free element.
void check_element_operator(double poisson, const ElementMatrix& unit) {
  Level level = make_level(1, 1);
  level.elementwise = true;
  level.unit = unit;
  level.poisson = poisson;
  level.moduli.assign(9, 0.0);
  level.moduli[4] = 1.0;
  for (ElementRow& row : level.element_rows) row.resize(1);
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

// Galerkin coarse level: a coarse DOF is fixed where the fine DOF at its node is; A_c = Pᵀ A P.
// Only the self and forward blocks are accumulated (the backward ones are their transposes,
// up to rounding); the self block's xy and yx entries are averaged.
Level coarsen(const Level& fine, const Coarsening1D& cx, const Coarsening1D& cy) {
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

  // x ← A⁻¹ b (padded vectors of the coarsest level).
  void solve(const Level& level, const double* b, double* x) {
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
          x[p] = level.free_mask[p] * y[index(i, j, r)];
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
      fine.poisson = problem.poisson_ratio;
      for (ElementRow& row : fine.element_rows) row.resize(mesh.nx);
      fine.moduli.assign(static_cast<std::size_t>(mesh.nx + 2) * (mesh.ny + 2), 0.0);
      for (int j = 0; j < mesh.ny; ++j) {
        for (int i = 0; i < mesh.nx; ++i) {
          fine.moduli[(i + 1) + (j + 1) * (mesh.nx + 2)] = problem.youngs_modulus[i + j * mesh.nx];
        }
      }
      finish_level(fine);
      check_element_operator(fine.poisson, fine.unit);
      levels_.push_back(std::move(fine));
    }
    while (levels_.back().dof_count() > kCoarsestMaxDofs &&
           (levels_.back().nx > 1 || levels_.back().ny > 1)) {
      transfers_.emplace_back(levels_.back().nx, levels_.back().ny);
      Level coarse = coarsen(levels_.back(), transfers_.back().x, transfers_.back().y);
      levels_.push_back(std::move(coarse));
    }
    for (std::size_t l = 0; l + 1 < levels_.size(); ++l) estimate_smoothing_interval(levels_[l]);
    coarsest_.factor(levels_.back());
    deflation_.setup(levels_.front());
    const std::size_t n = levels_.front().padded_dofs;
    r_.assign(n, 0.0);
    z_.assign(n, 0.0);
    p_.assign(n, 0.0);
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
    for (int j = 0; j <= fine.ny; ++j) {
      for (int c = 0; c < 2; ++c) {
        const std::size_t q = fine.index(0, j, c);
        const double* mask = fine.free_mask.data() + q;
        for (int i = 0; i <= fine.nx; ++i) {
          const std::size_t d = 2 * static_cast<std::size_t>(fine.node(i, j)) + c;
          fine.b[q + i] = mask[i] * load[d];
          fine.x[q + i] = mask[i] * displacement[d];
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
      for (int c = 0; c < 2; ++c) {
        const std::size_t q = fine.index(0, j, c);
        for (int i = 0; i <= fine.nx; ++i) {
          displacement[2 * static_cast<std::size_t>(fine.node(i, j)) + c] = fine.x[q + i];
        }
      }
    }
    report.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return report;
  }

 private:
  // r ← b − A x on level 0 (0 at fixed DOFs); returns ‖r‖₂.
  double true_residual() {
    Level& fine = levels_.front();
    apply(fine, fine.x.data(), r_.data());
    double norm2 = 0.0;
    for (std::size_t k = 0; k < fine.padded_dofs; ++k) {
      r_[k] = fine.free_mask[k] * fine.b[k] - r_[k];
      norm2 += r_[k] * r_[k];
    }
    return std::sqrt(norm2);
  }

  SolveReport conjugate_gradients(double load_norm) {
    cg_tolerance_ = params_.tolerance * load_norm;
    cg_residual_ = true_residual();
    SolveReport report;
    const CgOutcome outcome = preconditioned_cg(*this, params_.max_iterations);
    report.iterations = outcome.iterations;
    report.relative_residual =
        (outcome.ended_on_restart ? cg_residual_ : true_residual()) / load_norm;
    return report;
  }

  // The preconditioned_cg space (core/preconditioned_cg.hpp) on level 0: stop on ‖r‖₂ ≤
  // tolerance·‖f‖₂, confirmed with the true residual.
  friend CgOutcome cellmatrix::preconditioned_cg<>(MultigridSolver&, int);
  bool converged() const { return !(cg_residual_ > cg_tolerance_); }
  void precondition() {
    Level& fine = levels_.front();
    if (deflation_.active()) {
      deflation_.precondition(fine, r_.data(), z_.data(),
                              [&](const double* rr, double* zz) { vcycle(0, rr, zz); });
    } else {
      vcycle(0, r_.data(), z_.data());
    }
  }
  double residual_dot_preconditioned() const {
    return dot(levels_.front().padded_dofs, r_.data(), z_.data());
  }
  bool converged_at(double) const { return false; }
  // p ← z + βp (β = 0 on a restart) and q ← A p in one sweep; q is level 0's smoother
  // direction, free while CG runs.
  double direction_and_apply(double beta, bool) {
    Level& fine = levels_.front();
    return update_and_apply(fine, z_.data(), beta, p_.data(), fine.d.data());
  }
  void step(double alpha) {
    Level& fine = levels_.front();
    double* x = fine.x.data();
    const double* p = p_.data();
    const double* q = fine.d.data();
    double* r = r_.data();
    double norm2 = 0.0;
    for (std::size_t k = 0; k < fine.padded_dofs; ++k) {
      x[k] += alpha * p[k];
      r[k] -= alpha * q[k];
      norm2 += r[k] * r[k];
    }
    cg_residual_ = std::sqrt(norm2);
  }
  // Confirm a converged recurrence with the true residual; go on from it (restarted) if
  // rounding drifted.
  bool restart_after_step() {
    if (!(cg_residual_ <= cg_tolerance_)) return false;
    cg_residual_ = true_residual();
    return true;
  }

  // x ≈ A⁻¹ b on level l by one V-cycle from x = 0 (padded vectors of that level).
  void vcycle(std::size_t l, const double* b, double* x) {
    Level& level = levels_[l];
    if (l + 1 == levels_.size()) {
      coarsest_.solve(level, b, x);
      return;
    }
    Level& coarse = levels_[l + 1];
    Transfer& transfer = transfers_[l];
    smooth(level, b, x, true);
    restrict_residual(level, transfer, b, x, coarse);
    vcycle(l + 1, coarse.b.data(), coarse.x.data());
    prolongate_add(coarse, transfer, level, x);
    smooth(level, b, x, false);
  }

  IterativeSolverParams params_;
  std::vector<Level> levels_;
  std::vector<Transfer> transfers_;
  BandedCholesky coarsest_;
  RigidModeDeflation deflation_;
  std::vector<double> r_, z_, p_;  // CG residual, preconditioned residual, direction
  double cg_tolerance_ = 0.0;      // on ‖r‖₂
  double cg_residual_ = 0.0;       // ‖r‖₂ of the current r
};

}  // namespace

std::unique_ptr<LinearSolver> make_multigrid_solver(const IterativeSolverParams& params) {
  return std::make_unique<MultigridSolver>(params);
}

}  // namespace cellmatrix
