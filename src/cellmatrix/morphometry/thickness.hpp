// Branch thickness from the granulometry of the tissue (thesis §6.4.4 and §6.5.1, after
// Filatov et al.).
//
// M_A(r) = |A ∘ B^r| is the area of the opening of the tissue A by the disc of radius r
// (morphology.hpp). Branches of half-width below r vanish from the opening, so M_A falls
// steeply around the branches' radius and then levels off (what is left is the tissue's
// body). §6.5.1: find the first r₁ ≤ r_max with M_A(r₁) − M_A(r₁−1) < a₁ (a fast fall), then
// the first r₂ ∈ (r₁, r_max] with M_A(r₂) − M_A(r₂−1) > a₂ (a slow fall; r₂ = r_max if none);
// the thickness is the r whose M_A(r) is closest to ½(M_A(0) + M_A(r₂−1)). The thesis found
// a₁ and a₂ "experimentally" and does not give them; here they are fractions of M_A(0):
// a₁ = −fast_fall·M_A(0), a₂ = −slow_fall·M_A(0).
//
// The thickness is a disc radius, in sites, as in the thesis: a straight bar of width w
// (sites) gives floor((w − 1)/2), the largest r whose disc (2r + 1 sites across) fits. The
// "closest M_A(r)" rule jumps by a whole site when two radii are nearly equally close (a
// 9-wide branch on a body can give 4 or 5), so the crossing of the midpoint is also reported
// interpolated linearly between the two radii around it (a bar: floor((w − 1)/2) + ≈ 0.5).
// Without any fast fall (no branches, or branches too small to matter) the thesis takes the
// shortest of the four axial distances from the tissue's centre of mass to the medium, the
// radius of the unbranched aggregate; so does branch_thickness (`from_granulometry` false).
#pragma once

#include <cstdint>
#include <vector>

#include "cellmatrix/morphometry/image.hpp"

namespace cellmatrix::morphometry {

struct ThicknessOptions {
  int max_radius = 30;       // r_max, sites (§6.5.1)
  double fast_fall = 0.02;   // −a₁/M_A(0): a fall per unit radius steeper than this
  double slow_fall = 0.005;  // −a₂/M_A(0): a fall per unit radius flatter than this
  bool largest_component_only = true;
};

struct BranchThickness {
  double radius = 0.0;               // sites: the thesis's r with M_A(r) closest to the middle
  double interpolated_radius = 0.0;  // sites: where M_A crosses the middle, linear in r
  bool from_granulometry = false;    // false: the fallback radius of an unbranched aggregate
  int fast_radius = 0;               // r₁ (0 without a fast fall)
  int slow_radius = 0;               // r₂
  std::vector<std::int64_t> opening_areas;  // M_A(0 … r_max)
};

// The §6.5.1 rule on given M_A(0 … r_max).
BranchThickness thickness_from_granulometry(std::vector<std::int64_t> areas,
                                            const ThicknessOptions& options);
// Shortest of the four axial distances (sites) from the centre of mass (rounded to a pixel)
// to the last foreground pixel before the medium, 0 if the centre is not foreground; the
// same convention as the granulometry's radius (a bar of width 2k + 1 gives k).
double axial_radius(const BinaryImage& image);
BranchThickness branch_thickness(const BinaryImage& tissue, const ThicknessOptions& options = {});

}  // namespace cellmatrix::morphometry
