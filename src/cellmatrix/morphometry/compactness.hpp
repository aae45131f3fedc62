// Compactness of the tissue (thesis §6.4.4, eq. 6.12):
//   C_comp = A_tissue / A_convex hull,
// A_tissue the area (sites) of the largest connected component of the cell sites and
// A_convex hull the area of its convex hull. A site is the unit square around its coordinates,
// so the hull is that of the squares' corners and C_comp ≤ 1, with 1 exactly for a convex
// union of squares (a filled rectangle); a digitised disc of radius R stays within
// [πR² / π(R + √2/2)², 1] (see compactness_test.cpp). The thesis finds the hull with Graham's
// scan; here Boost.Geometry's convex_hull (its Graham–Andrew monotone chain) does it, on the outer
// corners of the first and last square of every row (the hull of a row of squares is the hull
// of its two ends, so this is exact).
#pragma once

#include "cellmatrix/lattice/lattice.hpp"
#include "cellmatrix/morphometry/image.hpp"

namespace cellmatrix::morphometry {

// Area (sites²) of the convex hull of the foreground squares; 0 for an empty image.
double convex_hull_area(const BinaryImage& image);
// |largest component| / its hull area (components by `adjacency`); 0 for an empty image.
double compactness(const BinaryImage& image, Adjacency adjacency = Adjacency::kEight);
// compactness(tissue_mask(lattice)): every cell site is tissue.
double tissue_compactness(const Lattice& lattice, Adjacency adjacency = Adjacency::kEight);

}  // namespace cellmatrix::morphometry
