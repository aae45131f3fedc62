// First-moment-of-area (FMA) traction of Lemmon & Romer: every node of a cell pulls on every
// other node of the same cell with a force proportional to their distance (thesis eq. 2.7,
// 3.6, 3.10, 4.9; model-spec §4).
//
//   F_i = μ_t · Σ_j (x_j − x_i),   μ_t = μ / t                                   (eq. 2.7)
//
// over the nodes j of the cell (see traction_model.hpp for which nodes belong to a cell);
// μ is the tension per unit length (N/m; the thesis's 0.01 nN/µm = 1e-5 N/m), t the substrate
// thickness (m; 10 µm), x in metres, so F is in N per metre of thickness. A node of several
// cells gets the sum of every cell's force.
//
// Variants:
//  * all pairs (ch. 2, eq. 2.7): every pair counts. Closed form F_i = μ_t·n_c·(x̄_c − x_i),
//    x̄_c the mean of the cell's n_c nodes: one pass over the nodes per MCS, no pair loop.
//  * line of sight (ch. 3 eq. 3.6/3.10, ch. 4 eq. 4.9): the pair (i, j) counts only if the
//    straight segment between the two nodes stays inside the cell, decided by
//    segment_in_cell() below (a Bresenham-type rasterisation, §3.5 and fig. 3.15).
//  * divide_by_area (ch. 4, eq. 4.9): F_i = μ·Σ_j (x_j − x_i) / (a·t), a the cell's area in
//    sites; combinable with either variant (ch. 4 uses it with line of sight).
//
// Each cell's forces sum to zero exactly: the pair sums are accumulated as integer node
// offsets (each visible unordered pair is evaluated once and adds +d to one end and −d to the
// other), and scaled to newtons only at the end.
//
// Implementation of line of sight (fma_traction.cpp): per cell, its bounding box is copied
// into bit rows (64 sites per word; the cell's sites, and "site or its neighbour" for ties;
// transposed if the box is wider than 64 sites), and the pairs are tested 64 at a time: for
// each node offset (dx, dy), the words of start nodes whose partner at +d is also a node are
// ANDed with the plane rows of the offset's tested sites, shifted by their column (the steps
// depend on the offset only and are tabulated once). Most pairs of a cell see each other, so
// the pairs that fail add ±d to their two ends, and each node's sum is the all-pairs closed
// form S − n·x less those (exact integers either way). Cells larger than 64 sites both ways
// walk each pair instead. A spread focal-adhesion cell of ≈ 1000 nodes (0.5 M pairs) takes
// ≈ 0.7 ms per call.
#pragma once

#include <cstdlib>
#include <memory>
#include <span>
#include <string_view>

#include "cellmatrix/traction/traction_model.hpp"

namespace cellmatrix {

namespace traction_detail {
struct Scratch;
struct LineOfSightScratch;
}  // namespace traction_detail

struct FmaParams {
  double traction = 1e-5;       // μ, N/m (0.01 nN/µm, ch. 2; ch. 3: 2.5e-6)
  double thickness_m = 10e-6;   // t, m
  double spacing_m = 2.5e-6;    // lattice spacing Δx, m
  bool line_of_sight = true;    // false: all pairs (ch. 2)
  bool divide_by_area = false;  // true: divide by the cell area in sites (ch. 4, eq. 4.9)
};

class FmaTraction final : public TractionModel {
 public:
  explicit FmaTraction(FmaParams params);
  ~FmaTraction() override;
  std::string_view name() const override { return "fma"; }
  // Not safe to call concurrently on one object (it reuses scratch buffers).
  void compute(const CpmState& state, std::span<Vec2> nodal_force) const override;
  const FmaParams& params() const { return params_; }

 private:
  void compute_all_pairs(const CpmState& state, std::span<Vec2> nodal_force) const;
  void compute_line_of_sight(const CpmState& state, std::span<Vec2> nodal_force) const;
  FmaParams params_;
  std::unique_ptr<traction_detail::Scratch> scratch_;
  std::unique_ptr<traction_detail::LineOfSightScratch> line_of_sight_;
};

// The line-of-sight rule: does the segment from node a = (ax, ay) to node b = (bx, by) stay
// inside the cell? in_cell(x, y) tells whether site (x, y) belongs to the cell; it is only
// asked about sites touched by the segment's bounding box widened by one site, i.e. sites
// with x in [min(ax,bx) − 1, max(ax,bx)] and y in [min(ay,by) − 1, max(ay,by)].
//
// Rule (thesis §3.5, fig. 3.15; model-spec §4). Let d = b − a. For an x-major segment
// (|dx| ≥ |dy|, dx ≠ 0) the segment crosses |dx| columns of sites; in every column ONE site
// is tested: the site containing the segment's point at the column's centre line. That point
// lies |dy/dx|·s above (sign of dy) the start node, s = c + ½ the distance from the start
// node to the centre of column c = 0 … |dx|−1 (so the tested row is floor(|dy/dx|·s) sites
// from the start in the sign of dy). When that point falls exactly on a grid line (a tie:
// |dy|·(2c+1) divisible by 2|dx|) the segment runs between two sites there and AT LEAST ONE
// of the two flanking sites must be in the cell. Axis-parallel segments (dy = 0) are the
// all-ties case: each unit edge needs at least one flanking site in the cell (FA code rule).
// y-major segments (|dy| > |dx|) likewise with x and y exchanged (one site per row).
// Diagonals (|dx| = |dy|) test exactly the sites the diagonal crosses.
//
// The test is geometric (the tested sites are defined by the segment, not by the walk), so
// it is symmetric by construction: segment_in_cell(a, b) == segment_in_cell(b, a) (i pulls j
// iff j pulls i), and a shape mirrored in x, in y (no ±45° bias, §3.5) or in the diagonal
// tests the mirrored sites. All arithmetic is integer. A segment of zero length is inside.
template <class InCell>
bool segment_in_cell(int ax, int ay, int bx, int by, InCell&& in_cell) {
  const int dx = bx - ax;
  const int dy = by - ay;
  const int adx = std::abs(dx);
  const int ady = std::abs(dy);
  if (adx >= ady) {
    if (adx == 0) return true;
    // Height of the segment above (in the sign of dy) the start node at the centre of column
    // c is ady·(2c+1)/(2·adx) = row + rem/(2·adx).
    const int sy = (dy > 0) - (dy < 0);
    const int den = 2 * adx;
    int row = 0;
    int rem = ady;
    for (int c = 0; c < adx; ++c) {
      const int x = dx > 0 ? ax + c : ax - 1 - c;
      if (rem == 0) {
        const int y = ay + sy * row;  // the grid line; sites y − 1 and y flank it
        if (!in_cell(x, y - 1) && !in_cell(x, y)) return false;
      } else {
        const int y = sy > 0 ? ay + row : ay - row - 1;
        if (!in_cell(x, y)) return false;
      }
      rem += 2 * ady;
      if (rem >= den) {
        rem -= den;
        ++row;
      }
    }
    return true;
  }
  const int sx = (dx > 0) - (dx < 0);
  const int den = 2 * ady;
  int column = 0;
  int rem = adx;
  for (int r = 0; r < ady; ++r) {
    const int y = dy > 0 ? ay + r : ay - 1 - r;
    if (rem == 0) {
      const int x = ax + sx * column;
      if (!in_cell(x - 1, y) && !in_cell(x, y)) return false;
    } else {
      const int x = sx > 0 ? ax + column : ax - column - 1;
      if (!in_cell(x, y)) return false;
    }
    rem += 2 * adx;
    if (rem >= den) {
      rem -= den;
      ++column;
    }
  }
  return true;
}

}  // namespace cellmatrix
