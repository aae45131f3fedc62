#include "cellmatrix/morphometry/measures.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <numeric>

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

int live_cells(const MeasureContext& c) {
  const CellRegistry& cells = c.state.cells();
  int live = 0;
  for (CellId id = 1; id < cells.cell_count(); ++id) live += cells.area(id) > 0 ? 1 : 0;
  return live;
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

double mean_adhesion_size(const MeasureContext& c) {
  if (c.fields == nullptr || !c.fields->has(std::string(kAdhesionSizeField))) return kUndefined;
  const auto& size = c.fields->get<double>(std::string(kAdhesionSizeField));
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
