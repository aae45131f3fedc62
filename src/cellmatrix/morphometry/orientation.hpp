// Orientation measures (thesis §3.5): the orientational order parameter S(r) and the
// orientation of cell aggregates (strings).
//
// Orientations are long-axis angles in degrees, counter-clockwise from +x, in [0, 180), from
// the second moments (CellShape::orientation_deg; model-spec §0: the covariance's major axis).
//
// S(r) (§3.5): for a cell σ with centre of mass X(σ), the local director n(X, r) is the
// average of the orientations v(σ(y)) of the cells at the sites y with |X − y| < r, one term
// per site (so a cell weighs by its sites inside the disc; medium sites do not count).
// Orientations are axes (v and −v are the same), so the average is taken over the doubled
// angles, n = ½·atan2(Σ sin 2φ, Σ cos 2φ), the director of the nematic tensor (a plain vector
// average would depend on the arbitrary sign of each v). θ = φ(σ) − n, and
//   S(r) = ⟨cos 2θ(X(σ), r)⟩_σ,
// 1 when all cells within r are parallel, ≈ 0 for random orientations (a finite sample of N
// independent cells gives about √(π/4N) with the global director). The disc uses the minimum
// image on periodic axes; on a walled axis it is cut by the lattice. The thesis's global
// order uses r = 1500 µm, more than the whole 400 × 400 lattice of 2.5 µm.
//
// Aggregate orientation (§3.5): the cell pattern (σ > 0) is closed with a line of 5 sites at
// the stretch angle, joining cells that touch along the stretch; the 8-connected components
// larger than 300 sites are the aggregates, each with the orientation of its second moments
// (as for one cell). Their mean is again the doubled-angle mean.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "cellmatrix/cells/cell_registry.hpp"
#include "cellmatrix/lattice/lattice.hpp"
#include "cellmatrix/morphometry/image.hpp"

namespace cellmatrix::morphometry {

// Shape of every cell, indexed by CellId (entry 0, the medium, is empty).
std::vector<CellShape> cell_shapes(const CellRegistry& cells);

// Axial mean (degrees in [0, 180)) of orientations, with optional weights (empty: equal);
// 0 for an empty set. The mean resultant length of the doubled angles (0 … 1) goes to
// `coherence` if given.
double mean_orientation_deg(std::span<const double> orientations_deg,
                            std::span<const double> weights = {}, double* coherence = nullptr);

// S(r), r in sites; shapes indexed by CellId (cell_shapes()). Cells without sites are left
// out; 0 without cells.
double order_parameter(const Lattice& lattice, std::span<const CellShape> shapes, double radius);
// S(r) with r larger than any distance on the lattice (the global order parameter).
double global_order_parameter(const Lattice& lattice, std::span<const CellShape> shapes);

// Second-moment shape of an image's foreground (centroid, length, orientation …).
CellShape image_shape(const BinaryImage& image);

struct Aggregate {
  std::int64_t area = 0;  // sites, after the closing
  CellShape shape;
};

struct AggregateOptions {
  int line_length = 5;          // sites (§3.5)
  std::int64_t min_area = 300;  // components larger than this, sites (§3.5)
};

struct AggregateOrientation {
  std::vector<Aggregate> aggregates;
  double mean_orientation_deg = 0.0;  // axial mean over the aggregates (unweighted)
};

AggregateOrientation aggregate_orientation(const BinaryImage& pattern, double stretch_angle_deg,
                                           const AggregateOptions& options = {});

}  // namespace cellmatrix::morphometry
