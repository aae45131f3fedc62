#include "cellmatrix/morphometry/measures.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <numeric>
#include <vector>

#include "cellmatrix/adhesions/focal_adhesion_model.hpp"
#include "cellmatrix/morphometry/adhesion_histogram.hpp"
#include "cellmatrix/morphometry/alignment.hpp"
#include "cellmatrix/morphometry/compactness.hpp"
#include "cellmatrix/morphometry/contacts.hpp"
#include "cellmatrix/morphometry/orientation.hpp"

namespace cellmatrix::morphometry {

namespace {

constexpr double kUndefined = std::numeric_limits<double>::quiet_NaN();

const Lattice& lattice_of(const MeasureContext& c) {
  return c.state.lattice();
}

// The live cells' ids, in id order.
std::vector<CellId> live_cell_ids(const MeasureContext& c) {
  const CellRegistry& cells = c.state.cells();
  std::vector<CellId> ids;
  for (CellId id = 1; id < cells.cell_count(); ++id) {
    if (cells.area(id) > 0) ids.push_back(id);
  }
  return ids;
}

int live_cells(const MeasureContext& c) {
  return static_cast<int>(live_cell_ids(c).size());
}

double cell_count(const MeasureContext& c) {
  return live_cells(c);
}

double tissue_area(const MeasureContext& c) {
  return static_cast<double>(tissue_mask(lattice_of(c)).count());
}

double compactness_measure(const MeasureContext& c) {
  return live_cells(c) > 0 ? tissue_compactness(lattice_of(c)) : kUndefined;
}

BranchStatistics branches(const MeasureContext& c) {
  return branch_lengths(tissue_mask(lattice_of(c)), c.skeleton);
}

double branch_count(const MeasureContext& c) {
  return branches(c).count;
}
double branch_length_mean(const MeasureContext& c) {
  return branches(c).mean_length;
}
double branch_length_total(const MeasureContext& c) {
  return branches(c).total_length;
}
double branch_length_thesis(const MeasureContext& c) {
  SkeletonOptions options = c.skeleton;
  options.removal_length = true;
  return branch_lengths(tissue_mask(lattice_of(c)), options).mean_removal_length;
}

double branch_thickness_measure(const MeasureContext& c) {
  if (live_cells(c) == 0) return kUndefined;
  return branch_thickness(tissue_mask(lattice_of(c)), c.thickness).radius;
}

double order_parameter_measure(const MeasureContext& c) {
  if (live_cells(c) == 0) return kUndefined;
  const std::vector<CellShape> shapes = cell_shapes(c.state.cells());
  return c.order_radius > 0.0 ? order_parameter(lattice_of(c), shapes, c.order_radius)
                              : global_order_parameter(lattice_of(c), shapes);
}

AggregateOrientation aggregates(const MeasureContext& c) {
  return aggregate_orientation(tissue_mask(lattice_of(c)), c.stretch_angle_deg);
}

double aggregate_count(const MeasureContext& c) {
  return static_cast<double>(aggregates(c).aggregates.size());
}

double aggregate_orientation_measure(const MeasureContext& c) {
  const AggregateOrientation a = aggregates(c);
  return a.aggregates.empty() ? kUndefined : a.mean_orientation_deg;
}

double contact_pair_count(const MeasureContext& c) {
  return static_cast<double>(contact_pairs(lattice_of(c)).size());
}

double contacts_per_cell(const MeasureContext& c) {
  const int live = live_cells(c);
  if (live == 0) return kUndefined;
  return 2.0 * contact_pair_count(c) / live;
}

double head_to_tail_with(const MeasureContext& c, AlignmentRule rule) {
  const std::vector<ContactPair> pairs = contact_pairs(lattice_of(c));
  if (pairs.empty()) return kUndefined;
  return head_to_tail_fraction(pairs, cell_shapes(c.state.cells()), rule);
}

double head_to_tail_obtuse_measure(const MeasureContext& c) {
  return head_to_tail_with(c, AlignmentRule::kObtuseAngle);
}

double head_to_tail_triangle_measure(const MeasureContext& c) {
  return head_to_tail_with(c, AlignmentRule::kTriangle);
}

// Fig. 2.4F and 3.2C count the two cells of a pair simulation at every sampled MCS, touching
// or not: the fraction over all pairs of live cells (O(N²): meant for few-cell scenarios).
double all_pairs_head_to_tail_with(const MeasureContext& c, AlignmentRule rule) {
  const std::vector<CellId> ids = live_cell_ids(c);
  if (ids.size() < 2) return kUndefined;
  const std::vector<CellShape> shapes = cell_shapes(c.state.cells());
  std::int64_t aligned = 0;
  std::int64_t pairs = 0;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    for (std::size_t j = i + 1; j < ids.size(); ++j) {
      const CellShape& a = shapes[ids[i]];
      const CellShape& b = shapes[ids[j]];
      if (!has_pair_triangle(a, b)) continue;
      aligned += head_to_tail(a, b, rule) ? 1 : 0;
      ++pairs;
    }
  }
  return pairs > 0 ? static_cast<double>(aligned) / static_cast<double>(pairs) : kUndefined;
}

double pair_head_to_tail_obtuse(const MeasureContext& c) {
  return all_pairs_head_to_tail_with(c, AlignmentRule::kObtuseAngle);
}

double pair_head_to_tail_triangle(const MeasureContext& c) {
  return all_pairs_head_to_tail_with(c, AlignmentRule::kTriangle);
}

// Fig. 3.2D: the angle of the line through the two cells' centroids, degrees in [0, 180)
// counter-clockwise from +x; undefined unless exactly two cells live.
double pair_axis_angle(const MeasureContext& c) {
  const std::vector<CellId> ids = live_cell_ids(c);
  if (ids.size() != 2) return kUndefined;
  const std::vector<CellShape> shapes = cell_shapes(c.state.cells());
  const double dx = shapes[ids[1]].centroid_x - shapes[ids[0]].centroid_x;
  const double dy = shapes[ids[1]].centroid_y - shapes[ids[0]].centroid_y;
  if (dx == 0.0 && dy == 0.0) return kUndefined;
  const double degrees = std::atan2(dy, dx) * 180.0 / std::numbers::pi;
  return std::fmod(degrees + 360.0, 180.0);
}

double mean_adhesion_size(const MeasureContext& c) {
  if (c.fields == nullptr || !c.fields->has(std::string(kAdhesionSizeField))) return kUndefined;
  const auto& size = c.fields->read<double>(std::string(kAdhesionSizeField));
  const SizeHistogram h = adhesion_size_histogram(lattice_of(c), size);
  return h.sites > 0 ? h.mean : kUndefined;
}

constexpr std::array kMeasures{
    ScalarMeasure{"cell_count", "cells", "cells with at least one site", cell_count},
    ScalarMeasure{"tissue_area", "sites", "sites with σ > 0", tissue_area},
    ScalarMeasure{"compactness", "1", "largest component / its convex hull area (eq. 6.12, §6.4.4)",
                  compactness_measure},
    ScalarMeasure{"branch_count", "branches",
                  "branches of the tissue's skeleton, spurs pruned (§6.4.4)", branch_count},
    ScalarMeasure{"branch_length_mean", "sites", "mean skeleton branch length (§6.4.4)",
                  branch_length_mean},
    ScalarMeasure{"branch_length_total", "sites", "total skeleton length (§6.4.4)",
                  branch_length_total},
    ScalarMeasure{"branch_length_thesis", "sites",
                  "mean branch length by the thesis's disc removal: pixels + 2w (§6.4.4)",
                  branch_length_thesis},
    ScalarMeasure{"branch_thickness", "sites",
                  "disc radius at which branches leave the opening (§6.4.4, §6.5.1)",
                  branch_thickness_measure},
    ScalarMeasure{"order_parameter", "1", "S(r) = <cos 2θ> to the local director within r (§3.5)",
                  order_parameter_measure},
    ScalarMeasure{"aggregate_count", "aggregates",
                  "components > 300 sites after closing along the stretch (§3.5)", aggregate_count},
    ScalarMeasure{"aggregate_orientation", "deg", "mean long-axis angle of the aggregates (§3.5)",
                  aggregate_orientation_measure},
    ScalarMeasure{"contact_pairs", "pairs", "pairs of cells with Moore-adjacent sites (fig. 2.4E)",
                  contact_pair_count},
    ScalarMeasure{"contacts_per_cell", "contacts", "mean number of contact partners per cell",
                  contacts_per_cell},
    ScalarMeasure{"head_to_tail_obtuse", "1",
                  "fraction of contacting pairs with an obtuse axis angle (fig. 2.4F)",
                  head_to_tail_obtuse_measure},
    ScalarMeasure{"head_to_tail_triangle", "1",
                  "fraction of contacting pairs aligned by the triangle rule (table 3.2)",
                  head_to_tail_triangle_measure},
    ScalarMeasure{"pair_head_to_tail_obtuse", "1",
                  "fraction of all pairs of cells, touching or not, with an obtuse axis angle "
                  "(fig. 2.4F)",
                  pair_head_to_tail_obtuse},
    ScalarMeasure{"pair_head_to_tail_triangle", "1",
                  "fraction of all pairs of cells, touching or not, aligned by the triangle "
                  "rule (fig. 3.2C, table 3.2)",
                  pair_head_to_tail_triangle},
    ScalarMeasure{"pair_axis_angle", "deg",
                  "angle of the line through the centroids of exactly two cells (fig. 3.2D)",
                  pair_axis_angle},
    ScalarMeasure{"mean_adhesion_size", "N units",
                  "mean focal-adhesion cluster size N over cell sites (ch. 4)", mean_adhesion_size},
};

}  // namespace

std::span<const ScalarMeasure> scalar_measures() {
  return kMeasures;
}

const ScalarMeasure* find_scalar_measure(std::string_view name) {
  const auto it = std::find_if(kMeasures.begin(), kMeasures.end(),
                               [&](const ScalarMeasure& m) { return m.name == name; });
  return it == kMeasures.end() ? nullptr : &*it;
}

}  // namespace cellmatrix::morphometry
