#include "cellmatrix/morphometry/orientation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cellmatrix/morphometry/test_images.hpp"

namespace cellmatrix::morphometry {
namespace {

using testing::bar;
using testing::ellipse;
using testing::paint;

// Axial difference in degrees, in [0, 90].
double axial_difference(double a, double b) {
  const double d = std::fmod(std::abs(a - b), 180.0);
  return std::min(d, 180.0 - d);
}

TEST(Orientation, EllipseAtAKnownAngle) {
  for (double angle : {0.0, 30.0, 75.0, 120.0, 160.0}) {
    BinaryImage image(100, 100);
    paint(image, ellipse(50.0, 50.0, 30.0, 8.0, angle));
    const CellShape shape = image_shape(image);
    // Digitising a 30 × 8 ellipse moves its axis by well under a degree.
    EXPECT_LT(axial_difference(shape.orientation_deg, angle), 1.0) << angle;
    EXPECT_NEAR(shape.centroid_x, 50.0, 0.05);
  }
}

TEST(Orientation, AxialMeanTreatsOppositeDirectionsAsOne) {
  const std::vector<double> angles{175.0, 5.0};
  double coherence = 0.0;
  EXPECT_LT(axial_difference(mean_orientation_deg(angles, {}, &coherence), 0.0), 1e-9);
  EXPECT_NEAR(coherence, std::cos(2.0 * 5.0 * std::numbers::pi / 180.0), 1e-12);
  const std::vector<double> weights{3.0, 1.0};
  // Doubled angles 20° (weight 3) and 100° (weight 1): ½·atan2(3 sin 20° + sin 100°, 3 cos 20° +
  // cos 100°).
  EXPECT_NEAR(mean_orientation_deg(std::vector<double>{10.0, 50.0}, weights), 18.62, 0.01);
}

TEST(AggregateOrientation, EllipticAggregateAlongTheStretch) {
  BinaryImage image(120, 120);
  paint(image, ellipse(60.0, 60.0, 40.0, 6.0, 30.0));
  const AggregateOrientation a = aggregate_orientation(image, 30.0);
  ASSERT_EQ(a.aggregates.size(), 1u);
  EXPECT_LT(axial_difference(a.aggregates[0].shape.orientation_deg, 30.0), 1.0);
  EXPECT_LT(axial_difference(a.mean_orientation_deg, 30.0), 1.0);
}

// Two 30 × 6 strings (180 sites each, below the 300-site threshold) 3 sites apart along x: the
// closing along a 0° stretch joins them into one aggregate of > 300 sites along 0°; along a
// 90° stretch it does not, and nothing is large enough to count.
TEST(AggregateOrientation, ClosingAlongTheStretchJoinsStrings) {
  BinaryImage image(100, 40);
  paint(image, bar(30.5, 20.5, 29.5, 5.5, 0.0));  // x 16 … 45, y 18 … 23
  paint(image, bar(63.5, 20.5, 29.5, 5.5, 0.0));  // x 49 … 78
  ASSERT_EQ(image.count(), 360);
  const AggregateOrientation along = aggregate_orientation(image, 0.0);
  ASSERT_EQ(along.aggregates.size(), 1u);
  EXPECT_GT(along.aggregates[0].area, 360);
  EXPECT_LT(axial_difference(along.mean_orientation_deg, 0.0), 0.5);
  EXPECT_TRUE(aggregate_orientation(image, 90.0).aggregates.empty());
}

// Cells on a grid of 5 × 5 blocks; the orientations are given (the measure only reads them).
struct BlockCells {
  CpmState state;
  std::vector<CellShape> shapes;
};

BlockCells block_cells(int blocks_x, int blocks_y, const std::function<double(int, int)>& angle,
                       Boundary boundary = Boundary::kWall) {
  BlockCells out{testing::make_state(5 * blocks_x, 5 * blocks_y, boundary, boundary), {}};
  out.shapes.emplace_back();
  for (int by = 0; by < blocks_y; ++by) {
    for (int bx = 0; bx < blocks_x; ++bx) {
      const CellId c = out.state.add_cell(1);
      testing::paint_cell(out.state, c, [=](double x, double y) {
        return x >= 5 * bx && x < 5 * bx + 5 && y >= 5 * by && y < 5 * by + 5;
      });
      CellShape s;
      s.centroid_x = 5 * bx + 2.0;
      s.centroid_y = 5 * by + 2.0;
      s.orientation_deg = angle(bx, by);
      out.shapes.push_back(s);
    }
  }
  return out;
}

TEST(OrderParameter, ParallelCellsAreFullyOrdered) {
  const BlockCells cells = block_cells(8, 6, [](int, int) { return 37.0; });
  for (double r : {2.0, 7.5, 20.0}) {
    EXPECT_NEAR(order_parameter(cells.state.lattice(), cells.shapes, r), 1.0, 1e-12) << r;
  }
  EXPECT_NEAR(global_order_parameter(cells.state.lattice(), cells.shapes), 1.0, 1e-12);
}

// 60 % of the cells at 0°, 40 % at 90°: the global director is 0°, so S = 0.6 − 0.4 = 0.2;
// within a radius smaller than a block each cell sees only itself, S = 1.
TEST(OrderParameter, TwoDomainsAreOrderedLocallyOnly) {
  const BlockCells cells = block_cells(10, 4, [](int bx, int) { return bx < 6 ? 0.0 : 90.0; });
  EXPECT_NEAR(global_order_parameter(cells.state.lattice(), cells.shapes), 0.2, 1e-12);
  EXPECT_NEAR(order_parameter(cells.state.lattice(), cells.shapes, 2.0), 1.0, 1e-12);
}

// 400 cells with independent uniform orientations: the global S is the mean resultant length
// R of the doubled angles, E[R] ≈ √(π/4N) = 0.044 and P(R > t) ≈ exp(−N t²) = 1.2e-4 at
// t = 0.15, so S < 0.15 for practically every seed (the seed is fixed).
TEST(OrderParameter, RandomOrientationsAreDisordered) {
  std::mt19937 engine(12345);
  std::uniform_real_distribution<double> uniform(0.0, 180.0);
  std::vector<double> angles(400);
  for (double& a : angles) a = uniform(engine);
  const BlockCells cells =
      block_cells(20, 20, [&](int bx, int by) { return angles[bx + 20 * by]; });
  const double s = global_order_parameter(cells.state.lattice(), cells.shapes);
  EXPECT_LT(std::abs(s), 0.15);
  double coherence = 0.0;
  mean_orientation_deg(angles, {}, &coherence);
  EXPECT_NEAR(s, coherence, 1e-9);  // equal areas: S is exactly R
}

// On a periodic lattice the discs wrap around: shifting the whole pattern by whole blocks
// (with wrap-around) leaves S(r) unchanged; on a walled lattice the edge cells see fewer
// neighbours and it changes.
TEST(OrderParameter, PeriodicDiscsWrapAround) {
  const auto angle = [](int bx, int by) { return (bx * 37 + by * 11) % 180 * 1.0; };
  const auto shifted = [&](int bx, int by) { return angle((bx + 3) % 6, by); };
  for (Boundary b : {Boundary::kPeriodic, Boundary::kWall}) {
    const BlockCells base = block_cells(6, 5, angle, b);
    const BlockCells moved = block_cells(6, 5, shifted, b);
    const double s0 = order_parameter(base.state.lattice(), base.shapes, 8.0);
    const double s1 = order_parameter(moved.state.lattice(), moved.shapes, 8.0);
    if (b == Boundary::kPeriodic) {
      EXPECT_NEAR(s0, s1, 1e-12);
    } else {
      EXPECT_GT(std::abs(s0 - s1), 1e-3);
    }
  }
}

}  // namespace
}  // namespace cellmatrix::morphometry
