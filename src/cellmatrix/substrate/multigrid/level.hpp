// Levels of the multigrid hierarchy: the padded node layout, coarse-stencil planes, 1D
// coarsening.
// Part of the multigrid solver (multigrid_solver.cpp has the overview). Header-only: the
// solver is one translation unit, so the kernels stay inlinable into the CG and V-cycle loops.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "cellmatrix/substrate/elastic_problem.hpp"

namespace cellmatrix::multigrid {

constexpr int kCoarsestMaxDofs = 2000;
constexpr int kSmoothingSteps = 3;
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
// left[I] and right[I]. The weights are 0, ½ and 1: exact in either precision.
template <class Real>
struct Coarsening1D {
  int coarse_elements = 0;
  std::vector<int> lo, hi, at;
  std::vector<Real> wlo, whi, left, right;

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
    left.assign(coarse_nodes, Real(0));
    right.assign(coarse_nodes, Real(0));
    auto weight = [&](int i, int coarse) {
      if (i < 0 || i > n) return Real(0);
      return (lo[i] == coarse ? wlo[i] : Real(0)) +
             (hi[i] == coarse && hi[i] != lo[i] ? whi[i] : Real(0));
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
template <class Real>
struct ElementRow {
  std::vector<Real> a, b, t, hx, hy;
  void resize(int nx) {
    for (auto* v : {&a, &b, &t, &hx, &hy}) v->assign(static_cast<std::size_t>(nx) + 2, Real(0));
  }
};

// A level with its vectors in `Real`: double for the conjugate-gradient iteration on level 0
// and for the set-up (Galerkin products, interval estimates, the coarsest factor), float for
// the V-cycle that preconditions it (LevelT<float> made by to_precision).
template <class Real>
struct LevelT {
  using Scalar = Real;
  int nx = 0, ny = 0;               // elements
  int px = 0;                       // padded nodes per row (nx + 3)
  std::size_t plane = 0;            // padded nodes: px · (ny + 3)
  std::size_t padded_dofs = 0;      // 2 · plane: x plane, then y plane
  bool elementwise = false;         // level 0 of a multilevel hierarchy
  std::vector<Real> moduli;         // elementwise: E of element (i, j) at i + j·nx
  ElementMatrix unit{};             // elementwise: K_e for E = 1
  double poisson = 0.0;             // elementwise
  std::vector<Real> stencil;        // otherwise: kStencilPlanes padded planes
  std::vector<std::uint8_t> fixed;  // per DOF 2·(i + j·(nx+1)) + component
  std::vector<Real> free_mask;      // padded: 1 free, 0 fixed or ghost
  std::vector<Real> inv_diag;       // padded: 1/A_dd, 0 fixed or ghost
  std::vector<Real> b, x, d;        // right-hand side, iterate, Chebyshev direction (padded)
  double theta = 1.0, delta = 0.5;  // Chebyshev interval [θ − δ, θ + δ]
  // Scratch: A u along one node row; element rows (elementwise; [2] stays 0).
  std::vector<Real> row_x, row_y;
  ElementRow<Real> element_rows[3];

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
  Real* stencil_plane(int k) { return &stencil[static_cast<std::size_t>(k) * plane]; }
  const Real* stencil_plane(int k) const { return &stencil[static_cast<std::size_t>(k) * plane]; }
  const Real* modulus_row(int j) const { return moduli.data() + static_cast<std::size_t>(j) * nx; }
  double modulus(int i, int j) const { return modulus_row(j)[i]; }
};

using Level = LevelT<double>;
using FloatLevel = LevelT<float>;

template <class Real = double>
LevelT<Real> make_level(int nx, int ny) {
  LevelT<Real> level;
  level.nx = nx;
  level.ny = ny;
  level.px = nx + 3;
  level.plane = static_cast<std::size_t>(nx + 3) * static_cast<std::size_t>(ny + 3);
  level.padded_dofs = 2 * level.plane;
  level.fixed.assign(static_cast<std::size_t>(level.dof_count()), 0);
  for (auto* v : {&level.free_mask, &level.inv_diag, &level.b, &level.x, &level.d}) {
    v->assign(level.padded_dofs, Real(0));
  }
  level.row_x.assign(static_cast<std::size_t>(nx) + 1, Real(0));
  level.row_y.assign(static_cast<std::size_t>(nx) + 1, Real(0));
  return level;
}

// The same level in another precision (the stencils, masks, inverse diagonal, moduli and
// Chebyshev interval; the work vectors zero).
template <class To, class From>
LevelT<To> to_precision(const LevelT<From>& from) {
  LevelT<To> to = make_level<To>(from.nx, from.ny);
  auto convert = [](const std::vector<From>& in) { return std::vector<To>(in.begin(), in.end()); };
  to.elementwise = from.elementwise;
  to.moduli = convert(from.moduli);
  to.unit = from.unit;
  to.poisson = from.poisson;
  to.stencil = convert(from.stencil);
  to.fixed = from.fixed;
  to.free_mask = convert(from.free_mask);
  to.inv_diag = convert(from.inv_diag);
  to.theta = from.theta;
  to.delta = from.delta;
  if (to.elementwise) {
    for (ElementRow<To>& row : to.element_rows) row.resize(to.nx);
  }
  return to;
}

}  // namespace cellmatrix::multigrid
