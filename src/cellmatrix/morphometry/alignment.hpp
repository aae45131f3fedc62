// Head-to-tail alignment of two cells (thesis ch. 2 fig. 2.4F and ch. 3 table 3.2).
//
// Both rules look at the triangle (A, B, C): A and B the centres of mass of the two cells, C
// the point where the lines through A and B along the cells' long axes cross. With φ_A, φ_B
// the axes' angles measured from the direction A → B, in [0°, 180°), the triangle's angles are
//   φ_A < φ_B (C on the left of A → B):  θ_A = φ_A,        θ_B = 180° − φ_B,  θ_C = φ_B − φ_A
//   φ_A > φ_B (C on the right):          θ_A = 180° − φ_A,  θ_B = φ_B,        θ_C = φ_A − φ_B
// and for parallel axes (C at infinity) the limit θ_C = 0, θ_A = φ_A, θ_B = 180° − φ_A.
//
// Fig. 2.4F (ch. 2): the angle α between the two long axes, at their crossing C, is θ_C; the
// pair is head-to-tail when it is obtuse, α ≥ 90°. This reading (the angle of the triangle at
// C, not either of the two angles two lines make) is the one under which uncorrelated
// orientations give the quarter of obtuse angles the thesis quotes as the chance level:
// θ_C = |φ_A − φ_B| with φ_A, φ_B independent and uniform is ≥ 90° with probability 1/4.
// Nearly collinear cells give θ_C ≈ 0° or ≈ 180° depending on whether the axes cross between
// or beyond the cells, which the ch. 3 rule repairs.
//
// Table 3.2 (ch. 3), with θ₁ ≤ θ₂ the angles at the two centres of mass and θ₃ = θ_C (only one
// angle of a triangle can be ≥ 90°, so θ₂ is the one at a centroid that can be obtuse):
//   case 1  θ₁, θ₂, θ₃ < 90°   not aligned
//   case 2  θ₃ ≥ 90°           aligned
//   case 3  90° < θ₂ < 135°    not aligned  (θ₂ = 90° exactly is counted here)
//   case 4  θ₂ ≥ 135°          aligned      (both axes within 45° of the line A–B)
#pragma once

#include <span>

#include "cellmatrix/cells/cell_registry.hpp"
#include "cellmatrix/morphometry/contacts.hpp"

namespace cellmatrix::morphometry {

struct PairTriangle {
  double at_first = 0.0;     // θ_A, degrees
  double at_second = 0.0;    // θ_B
  double at_crossing = 0.0;  // θ_C
};

// Whether the two centroids differ, so that the line A → B and the triangle exist. Two
// touching cells can share a centroid: with Moore connectivity the 2-site cells
// {(0,0), (1,1)} and {(1,0), (0,1)} both have theirs at (0.5, 0.5).
bool has_pair_triangle(const CellShape& first, const CellShape& second);

// The triangle of two cells' centroids and axes; centroids must differ (has_pair_triangle).
PairTriangle pair_triangle(const CellShape& first, const CellShape& second);

enum class AlignmentRule { kObtuseAngle, kTriangle };

// Fig. 2.4F: θ_C ≥ 90°.
bool head_to_tail_obtuse(const CellShape& first, const CellShape& second);
// Table 3.2: case 2 or case 4.
bool head_to_tail_triangle(const CellShape& first, const CellShape& second);
bool head_to_tail(const CellShape& first, const CellShape& second, AlignmentRule rule);

// Fraction of the contacting pairs that are head-to-tail, over the pairs with a triangle
// (has_pair_triangle); shapes indexed by CellId. 0 without such pairs.
double head_to_tail_fraction(std::span<const ContactPair> pairs, std::span<const CellShape> shapes,
                             AlignmentRule rule);

}  // namespace cellmatrix::morphometry
