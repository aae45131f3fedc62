#include "cellmatrix/cells/cell_registry.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace cellmatrix {
namespace {

CellRegistry registry(int period_x = 0) {
  return CellRegistry({{"medium", 0}, {"cell", 50}}, period_x, 0);
}

TEST(CellRegistry, AddsCellsWithKindAndTargetArea) {
  CellRegistry cells = registry();
  const CellId c = cells.add_cell(1);
  EXPECT_EQ(c, 1u);
  EXPECT_EQ(cells.kind(c), 1);
  EXPECT_EQ(cells.target_area(c), 50.0);
  EXPECT_EQ(cells.find_kind("cell"), 1);
  EXPECT_EQ(cells.find_kind("nope"), cells.kind_count());
  EXPECT_THROW(cells.add_cell(0), std::invalid_argument);
}

// A horizontal bar 9 × 1: length 4·sqrt(var) with var = (9² − 1)/12, orientation 0°.
TEST(CellShape, HorizontalBar) {
  CellRegistry cells = registry();
  const CellId c = cells.add_cell(1);
  for (int x = 0; x < 9; ++x) cells.add_site(c, 10 + x, 5);
  const CellShape s = cells.shape(c);
  EXPECT_DOUBLE_EQ(s.centroid_x, 14.0);
  EXPECT_DOUBLE_EQ(s.centroid_y, 5.0);
  EXPECT_NEAR(s.length, 4.0 * std::sqrt(80.0 / 12.0), 1e-12);
  EXPECT_NEAR(s.eccentricity, 1.0, 1e-12);
  EXPECT_NEAR(s.orientation_deg, 0.0, 1e-9);
}

// A diagonal bar along 45°.
TEST(CellShape, DiagonalBarPointsAt45Degrees) {
  CellRegistry cells = registry();
  const CellId c = cells.add_cell(1);
  for (int i = 0; i < 7; ++i) cells.add_site(c, i, i);
  EXPECT_NEAR(cells.shape(c).orientation_deg, 45.0, 1e-9);
  CellRegistry other = registry();
  const CellId d = other.add_cell(1);
  for (int i = 0; i < 7; ++i) other.add_site(d, i, 10 - i);
  EXPECT_NEAR(other.shape(d).orientation_deg, 135.0, 1e-9);
}

// A 3 × 3 square is round: eccentricity 0.
TEST(CellShape, SquareIsRound) {
  CellRegistry cells = registry();
  const CellId c = cells.add_cell(1);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x) cells.add_site(c, x, y);
  EXPECT_NEAR(cells.shape(c).eccentricity, 0.0, 1e-12);
}

// A 2 × 4 rectangle: variances (2²−1)/12 = 0.25 and (4²−1)/12 = 1.25, ratio 0.2.
TEST(CellShape, RectangleEccentricityDefinitions) {
  CellRegistry cells = registry();
  const CellId c = cells.add_cell(1);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 2; ++x) cells.add_site(c, x, y);
  const CellShape s = cells.shape(c);
  EXPECT_NEAR(s.eccentricity, std::sqrt(1 - 0.04), 1e-12);
  EXPECT_NEAR(s.eccentricity_axes, std::sqrt(1 - 0.2), 1e-12);
  EXPECT_NEAR(s.orientation_deg, 90.0, 1e-9);
}

// On a periodic axis a cell straddling the edge keeps a continuous centroid.
TEST(CellRegistry, PeriodicCentroidIsUnwrapped) {
  CellRegistry cells = registry(20);
  const CellId c = cells.add_cell(1);
  cells.add_site(c, 19, 0);
  cells.add_site(c, 0, 0);
  cells.add_site(c, 1, 0);
  EXPECT_NEAR(cells.shape(c).centroid_x, 20.0, 1e-12);  // sites at 19, 20, 21
  cells.remove_site(c, 19, 0);
  EXPECT_NEAR(cells.shape(c).centroid_x, 20.5, 1e-12);
}

}  // namespace
}  // namespace cellmatrix
