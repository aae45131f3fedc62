#include "cellmatrix/morphometry/measures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "cellmatrix/adhesions/focal_adhesion_model.hpp"
#include "cellmatrix/cpm/terms/adhesion_term.hpp"
#include "cellmatrix/cpm/terms/area_terms.hpp"
#include "cellmatrix/cpm/terms/chemical_terms.hpp"
#include "cellmatrix/cpm/testing.hpp"
#include "cellmatrix/morphometry/adhesion_histogram.hpp"
#include "cellmatrix/morphometry/compactness.hpp"
#include "cellmatrix/morphometry/energy_ledger.hpp"
#include "cellmatrix/morphometry/test_images.hpp"

namespace cellmatrix::morphometry {
namespace {

TEST(Measures, RegistryNamesAreUniqueAndFound) {
  std::set<std::string> names;
  for (const ScalarMeasure& m : scalar_measures()) {
    EXPECT_TRUE(names.insert(std::string(m.name)).second) << m.name;
    EXPECT_FALSE(m.unit.empty()) << m.name;
    EXPECT_FALSE(m.definition.empty()) << m.name;
    EXPECT_EQ(find_scalar_measure(m.name), &m);
  }
  EXPECT_EQ(find_scalar_measure("no_such_measure"), nullptr);
}

TEST(Measures, EveryMeasureEvaluatesOnAConfiguration) {
  cellmatrix::testing::TestLatticeOptions o;
  o.width = o.height = 60;
  o.cells = 30;
  o.kinds = 1;
  const CpmState state = cellmatrix::testing::make_random_state(o, 4);
  const MeasureContext context{state};
  for (const ScalarMeasure& m : scalar_measures()) {
    const double value = m.evaluate(context);
    if (m.name == "mean_adhesion_size") {
      EXPECT_TRUE(std::isnan(value));  // no adhesion field in the context
    } else if (m.name == "pair_axis_angle") {
      EXPECT_TRUE(std::isnan(value));  // defined for exactly two cells only
    } else if (m.name == "aggregate_orientation") {
      // Undefined exactly when there is no aggregate.
      EXPECT_EQ(std::isnan(value), find_scalar_measure("aggregate_count")->evaluate(context) == 0);
    } else {
      EXPECT_TRUE(std::isfinite(value)) << m.name;
    }
  }
  EXPECT_DOUBLE_EQ(find_scalar_measure("compactness")->evaluate(context),
                   tissue_compactness(state.lattice()));
  EXPECT_GT(find_scalar_measure("cell_count")->evaluate(context), 10.0);
}

// Two 11 × 3 bars: side by side along x (collinear axes: the ch. 3 triangle rule calls them
// aligned, case 4; the fig. 2.4F angle at the crossing is 0, not obtuse), then one above the
// other (parallel axes across the line of centroids: case 3, not aligned). The pair measures
// count the pair although the bars do not touch.
TEST(Measures, PairMeasuresCountEveryPairOfCells) {
  const auto measure = [](const CpmState& state, const char* name) {
    return find_scalar_measure(name)->evaluate(MeasureContext{state});
  };
  const auto bar = [](int x0, int y0) {
    return [=](double x, double y) { return x >= x0 && x < x0 + 11 && y >= y0 && y < y0 + 3; };
  };
  CpmState in_line = testing::make_state(60, 60);
  testing::paint_cell(in_line, in_line.add_cell(1), bar(5, 10));
  EXPECT_TRUE(std::isnan(measure(in_line, "pair_axis_angle")));  // one cell
  EXPECT_TRUE(std::isnan(measure(in_line, "pair_head_to_tail_triangle")));
  testing::paint_cell(in_line, in_line.add_cell(1), bar(30, 10));
  EXPECT_EQ(measure(in_line, "contact_pairs"), 0.0);
  EXPECT_DOUBLE_EQ(measure(in_line, "pair_axis_angle"), 0.0);
  EXPECT_EQ(measure(in_line, "pair_head_to_tail_triangle"), 1.0);
  EXPECT_EQ(measure(in_line, "pair_head_to_tail_obtuse"), 0.0);

  CpmState stacked = testing::make_state(60, 60);
  testing::paint_cell(stacked, stacked.add_cell(1), bar(5, 10));
  testing::paint_cell(stacked, stacked.add_cell(1), bar(5, 30));
  EXPECT_DOUBLE_EQ(measure(stacked, "pair_axis_angle"), 90.0);
  EXPECT_EQ(measure(stacked, "pair_head_to_tail_triangle"), 0.0);
  EXPECT_EQ(measure(stacked, "pair_head_to_tail_obtuse"), 0.0);
  testing::paint_cell(stacked, stacked.add_cell(1), bar(40, 50));
  EXPECT_TRUE(std::isnan(measure(stacked, "pair_axis_angle")));  // three cells
}

// Two touching 2-site cells crossing on the diagonals share their centroid (the confluent
// ch. 3 scenario makes them in its first MCS): no line of centroids, so the contact-pair
// alignment skips the pair instead of failing, and counts the others. Beside them two bars
// touch end to end (collinear: aligned by the triangle rule, not obtuse).
TEST(Measures, ContactAlignmentSkipsPairsWithACommonCentroid) {
  CpmState state = testing::make_state(60, 60);
  const CellId first = state.add_cell(1);
  const CellId second = state.add_cell(1);
  testing::paint_cell(state, first, [](double x, double y) {
    return (x == 10 && y == 10) || (x == 11 && y == 11);
  });
  testing::paint_cell(state, second, [](double x, double y) {
    return (x == 11 && y == 10) || (x == 10 && y == 11);
  });
  const auto bar = [](int x0) {
    return [=](double x, double y) { return x >= x0 && x < x0 + 11 && y >= 30 && y < 33; };
  };
  testing::paint_cell(state, state.add_cell(1), bar(5));
  testing::paint_cell(state, state.add_cell(1), bar(16));
  const MeasureContext context{state};
  EXPECT_EQ(find_scalar_measure("contact_pairs")->evaluate(context), 2.0);
  EXPECT_EQ(find_scalar_measure("head_to_tail_triangle")->evaluate(context), 1.0);
  EXPECT_EQ(find_scalar_measure("head_to_tail_obtuse")->evaluate(context), 0.0);
}

TEST(Measures, UndefinedWithoutCells) {
  const CpmState state = testing::make_state(20, 20);
  const MeasureContext context{state};
  EXPECT_TRUE(std::isnan(find_scalar_measure("compactness")->evaluate(context)));
  EXPECT_TRUE(std::isnan(find_scalar_measure("order_parameter")->evaluate(context)));
  EXPECT_EQ(find_scalar_measure("cell_count")->evaluate(context), 0.0);
}

// A 10 × 10 cell with N = 0, 10, 20, … across its columns; bins of 39 units.
TEST(AdhesionHistogram, CountsCellSitesBySize) {
  CpmState state = testing::make_state(20, 20);
  const CellId a = state.add_cell(1);
  testing::paint_cell(state, a, [](double x, double y) { return x < 10 && y < 10; });
  FieldRegistry fields;
  SiteField<double>& size = add_adhesion_fields(fields, LatticeGeometry(state.lattice()));
  for (int y = 0; y < 10; ++y) {
    for (int x = 0; x < 10; ++x) size.at(x, y) = 10.0 * x * (x < 9 ? 1.0 : 100.0);
  }
  const SizeHistogram h = adhesion_size_histogram(state.lattice(), size);
  EXPECT_EQ(h.sites, 100);
  // N = 0, 10, 20, 30 → bin 0; 40, 50, 60, 70 → bin 1; 80 → bin 2; 9000 → the last bin.
  EXPECT_EQ(h.counts[0], 40);
  EXPECT_EQ(h.counts[1], 40);
  EXPECT_EQ(h.counts[2], 10);
  EXPECT_EQ(h.counts[9], 10);
  EXPECT_NEAR(h.mean, (10.0 * 36 + 9000.0) / 10.0, 1e-9);
  HistogramOptions no_empty;
  no_empty.include_empty = false;
  EXPECT_EQ(adhesion_size_histogram(state.lattice(), size, no_empty).sites, 90);
  const MeasureContext context{state, &fields};
  EXPECT_NEAR(find_scalar_measure("mean_adhesion_size")->evaluate(context), h.mean, 1e-12);
}

// Twelve cells of one kind on 40 × 40 with adhesion and a relative area term, the bias (if
// any) between the two terms; 20 MCS of the plain sampler at T = 4, recorded by the ledger.
struct LedgerRun {
  double start = 0.0;   // H at MCS 0
  double change = 0.0;  // H(20) − H(0)
  CumulativeEnergy ledger;
  SweepStatistics totals;
};

LedgerRun run_ledger(std::unique_ptr<CopyBias> (*make_bias)(const CpmState&)) {
  cellmatrix::testing::TestLatticeOptions o;
  o.width = o.height = 40;
  o.cells = 12;
  o.kinds = 1;
  CpmState state = cellmatrix::testing::make_random_state(o, 8);
  Hamiltonian h;
  std::vector<double> j{0.0, 2.0, 2.0, 4.0};  // medium–medium, medium–cell, cell–cell
  h.add_term(std::make_unique<AdhesionTerm>(AdhesionParams{j, Neighbourhood::of_order(2)},
                                            state.lattice(), state.cells().kind_count()));
  if (make_bias != nullptr) h.add_bias(make_bias(state));
  h.add_term(std::make_unique<CellAreaTerm<RelativeAreaLaw>>(
      RelativeAreaLaw{std::vector<double>(2, 20.0)}));
  PlainSampler sampler(state.lattice(), Neighbourhood::of_order(2));
  LedgerRun run;
  run.start = h.total_energy(state);
  run.ledger.record(0, run.totals);
  for (int mcs = 1; mcs <= 20; ++mcs) {
    RandomStream random(3, 1, static_cast<std::uint64_t>(mcs));
    run.totals += sampler.sweep(state, h, 4.0, random);
    run.ledger.record(mcs, run.totals);
  }
  run.change = h.total_energy(state) - run.start;
  return run;
}

// The accumulated ΔH of the accepted copies equals H(t) − H(0) for terms with an energy.
TEST(CumulativeEnergy, MatchesTheChangeOfTheTotalEnergy) {
  const LedgerRun run = run_ledger(nullptr);
  ASSERT_EQ(run.ledger.series().size(), 21u);
  EXPECT_EQ(run.ledger.series()[0].cumulative, 0.0);
  EXPECT_NEAR(run.ledger.current(), run.change, 1e-9 * std::abs(run.start));
  EXPECT_NE(run.change, 0.0);
  EXPECT_EQ(run.totals.accepted_bias_work, 0.0);
}

// With a copy bias (chemotaxis up a linear gradient, eq. 6.2's kind) the cells' copies are
// biased, yet the ledger of accepted ΔH is still the change of H exactly, and the bias work
// is kept apart: negative, since the accepted copies go mostly up the gradient.
TEST(CumulativeEnergy, StaysTheChangeOfTheTotalEnergyWithACopyBias) {
  static std::unique_ptr<SiteField<double>> gradient;
  const LedgerRun run = run_ledger([](const CpmState& state) -> std::unique_ptr<CopyBias> {
    gradient = std::make_unique<SiteField<double>>(LatticeGeometry(state.lattice()), 0.0);
    for (int y = 0; y < 40; ++y) {
      for (int x = 0; x < 40; ++x) gradient->at(x, y) = 0.1 * x;
    }
    return std::make_unique<ChemotaxisBias>(20.0, false, *gradient);
  });
  EXPECT_NEAR(run.ledger.current(), run.change, 1e-9 * std::abs(run.start));
  EXPECT_LT(run.totals.accepted_bias_work, 0.0);
}

}  // namespace
}  // namespace cellmatrix::morphometry
