#include "cellmatrix/morphometry/compactness.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "cellmatrix/morphometry/test_images.hpp"

namespace cellmatrix::morphometry {
namespace {

using testing::paint_disc;
using testing::paint_rectangle;

TEST(Compactness, FilledRectangleIsExactlyOne) {
  BinaryImage image(40, 30);
  paint_rectangle(image, 5, 4, 24, 13);
  EXPECT_DOUBLE_EQ(convex_hull_area(image), 200.0);
  EXPECT_DOUBLE_EQ(compactness(image), 1.0);
}

// An L of two 3-wide arms in a 10 × 10 box: 51 sites; the hull of the squares is the box less
// the triangle (3,10)–(10,10)–(10,3) of area 7·7/2, i.e. 75.5 (in corner coordinates).
TEST(Compactness, LShapeHasTheKnownHullArea) {
  BinaryImage image(20, 20);
  paint_rectangle(image, 2, 2, 11, 4);  // horizontal arm 10 × 3
  paint_rectangle(image, 2, 5, 4, 11);  // vertical arm 3 × 7
  EXPECT_EQ(image.count(), 51);
  EXPECT_DOUBLE_EQ(convex_hull_area(image), 75.5);
  EXPECT_DOUBLE_EQ(compactness(image), 51.0 / 75.5);
}

// Every corner of a square whose centre lies within R of the disc centre is within
// R + √2/2, so the hull area is at most π(R + √2/2)²: C ≥ |disc| / π(R + √2/2)² (0.933 at
// R = 20, 0.965 at R = 40), and C ≤ 1 always. The lower bound is not slack: the true value at
// R = 40 is ≈ 0.98.
TEST(Compactness, DigitisedDiscIsCloseToOneWithinTheDiscretisationBound) {
  for (double r : {20.0, 40.0}) {
    BinaryImage image(100, 100);
    paint_disc(image, 50.0, 50.0, r);
    const double bound =
        static_cast<double>(image.count()) /
        (std::numbers::pi * (r + 0.5 * std::numbers::sqrt2) * (r + 0.5 * std::numbers::sqrt2));
    const double c = compactness(image);
    EXPECT_GE(c, bound) << "R " << r;
    EXPECT_LE(c, 1.0);
  }
}

TEST(Compactness, RingHasTheHullOfItsDisc) {
  BinaryImage disc(80, 80), ring(80, 80);
  paint_disc(disc, 40.0, 40.0, 25.0);
  testing::paint(ring, [](double x, double y) {
    const double r2 = (x - 40) * (x - 40) + (y - 40) * (y - 40);
    return r2 <= 25.0 * 25.0 && r2 > 15.0 * 15.0;
  });
  EXPECT_DOUBLE_EQ(convex_hull_area(ring), convex_hull_area(disc));
  EXPECT_DOUBLE_EQ(compactness(ring), static_cast<double>(ring.count()) / convex_hull_area(disc));
  EXPECT_LT(compactness(ring), 0.7);  // (25² − 15²)/25² = 0.64 for the continuous ring
}

TEST(Compactness, OnlyTheLargestComponentCounts) {
  BinaryImage image(60, 60);
  paint_rectangle(image, 5, 5, 24, 24);
  paint_rectangle(image, 40, 40, 41, 41);  // a detached cell far away
  EXPECT_DOUBLE_EQ(compactness(image), 1.0);
  EXPECT_DOUBLE_EQ(compactness(BinaryImage(5, 5)), 0.0);
}

TEST(Compactness, TissueOfTheLatticeIsEveryCellSite) {
  CpmState state = testing::make_state(30, 30);
  const CellId a = state.add_cell(1);
  const CellId b = state.add_cell(1);
  testing::paint_cell(state, a,
                      [](double x, double y) { return x >= 5 && x < 15 && y >= 5 && y < 10; });
  testing::paint_cell(state, b,
                      [](double x, double y) { return x >= 5 && x < 15 && y >= 10 && y < 15; });
  EXPECT_DOUBLE_EQ(tissue_compactness(state.lattice()), 1.0);  // two cells, one 10 × 10 square
}

}  // namespace
}  // namespace cellmatrix::morphometry
