#include "cellmatrix/cpm/terms/chemical_terms.hpp"

#include <gtest/gtest.h>

#include "cellmatrix/cpm/testing.hpp"

namespace cellmatrix {
namespace {

struct Bench {
  CpmState state = testing::make_random_state(
      [] {
        testing::TestLatticeOptions o;
        o.cells = 0;
        return o;
      }(),
      1);
  SiteField<double> field{LatticeGeometry(state.lattice()), 0.0};
  CellId a = state.add_cell(1);
  CellId b = state.add_cell(2);
  CopyAttempt copy(int sx, int sy, int tx, int ty, CellId source, CellId target) const {
    return {state.lattice().index(sx, sy),
            state.lattice().index(tx, ty),
            source,
            target,
            sx - tx,
            sy - ty};
  }
};

// ΔH = +χ·c(x′) for an extension into the medium (eq. 6.11); 0 for retractions; cell–cell
// extensions only with cell_cell.
TEST(ChemicalTerms, ChemoinhibitionByHand) {
  Bench s;
  s.field.at(5, 5) = 0.2;
  s.field.at(4, 5) = 0.9;
  const ChemoinhibitionBias medium_only(250.0, false, s.field);
  const ChemoinhibitionBias also_cells(250.0, true, s.field);
  EXPECT_DOUBLE_EQ(medium_only.bias(s.copy(4, 5, 5, 5, s.a, kMediumCell), s.state), 50.0);
  EXPECT_EQ(medium_only.bias(s.copy(4, 5, 5, 5, kMediumCell, s.a), s.state), 0.0);
  EXPECT_EQ(medium_only.bias(s.copy(4, 5, 5, 5, s.a, s.b), s.state), 0.0);
  EXPECT_DOUBLE_EQ(also_cells.bias(s.copy(4, 5, 5, 5, s.a, s.b), s.state), 50.0);
}

// ΔH = −λ_c·(c(x′) − c(x)) for extensions; contact inhibition drops cell–cell extensions.
TEST(ChemicalTerms, ChemotaxisByHand) {
  Bench s;
  s.field.at(5, 5) = 0.7;  // target
  s.field.at(4, 5) = 0.2;  // source
  const ChemotaxisBias free(10.0, false, s.field);
  const ChemotaxisBias inhibited(10.0, true, s.field);
  EXPECT_DOUBLE_EQ(free.bias(s.copy(4, 5, 5, 5, s.a, kMediumCell), s.state), -5.0);
  EXPECT_DOUBLE_EQ(free.bias(s.copy(4, 5, 5, 5, s.a, s.b), s.state), -5.0);
  EXPECT_EQ(inhibited.bias(s.copy(4, 5, 5, 5, s.a, s.b), s.state), 0.0);
  EXPECT_EQ(free.bias(s.copy(4, 5, 5, 5, kMediumCell, s.a), s.state), 0.0);
}

// Fields change between MCS; the terms read them live.
TEST(ChemicalTerms, ReadTheFieldLive) {
  Bench s;
  const ChemoinhibitionBias bias(2.0, false, s.field);
  const CopyAttempt attempt = s.copy(4, 5, 5, 5, s.a, kMediumCell);
  EXPECT_EQ(bias.bias(attempt, s.state), 0.0);
  s.field.at(5, 5) = 3.0;
  EXPECT_DOUBLE_EQ(bias.bias(attempt, s.state), 6.0);
}

}  // namespace
}  // namespace cellmatrix
