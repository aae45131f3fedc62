#include "cellmatrix/lattice/lattice.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <set>
#include <stdexcept>

namespace cellmatrix {
namespace {

TEST(Neighbourhood, OrdersHaveTheExpectedSizes) {
  const int expected[] = {4, 8, 12, 20, 24, 28, 36, 44, 48, 56};
  for (int order = 1; order <= 10; ++order) {
    EXPECT_EQ(Neighbourhood::of_order(order).size(), expected[order - 1]) << "order " << order;
  }
}

TEST(Neighbourhood, ShellDistances) {
  const int expected[] = {1, 2, 4, 5, 8, 9, 10, 13, 16, 17};
  for (int n = 1; n <= 10; ++n) EXPECT_EQ(squared_distance_of_shell(n), expected[n - 1]);
}

TEST(Neighbourhood, DiscOfRadiusTenHas316Sites) {
  EXPECT_EQ(Neighbourhood::disc(10).size(), 316);
  EXPECT_EQ(Neighbourhood::disc(10).reach(), 10);
}

TEST(Neighbourhood, StencilsAreSymmetric) {
  for (int order = 1; order <= 10; ++order) {
    const Neighbourhood stencil = Neighbourhood::of_order(order);
    const auto& offsets = stencil.offsets();
    std::set<std::pair<int, int>> set;
    for (const Offset& o : offsets) set.insert({o.dx, o.dy});
    for (const Offset& o : offsets) EXPECT_TRUE(set.count({-o.dx, -o.dy}));
  }
}

TEST(Neighbourhood, RejectsBadOrders) {
  EXPECT_THROW(Neighbourhood::of_order(0), std::invalid_argument);
  EXPECT_THROW(Neighbourhood::of_order(11), std::invalid_argument);
}

TEST(Lattice, WallsHoldOutsideValue) {
  Lattice lattice(5, 4, Boundary::kWall, Boundary::kWall, 2);
  EXPECT_EQ(lattice.at(0, 0), kMediumCell);
  EXPECT_EQ(lattice.at(lattice.index(0, 0) - 1), kOutsideLattice);
  EXPECT_EQ(lattice.real_site(lattice.index(0, 0) - 1), -1);
  EXPECT_EQ(lattice.x_of(lattice.index(3, 2)), 3);
  EXPECT_EQ(lattice.y_of(lattice.index(3, 2)), 2);
  EXPECT_EQ(lattice.site_count(), 20);
}

TEST(Lattice, PeriodicHaloMirrorsTheOtherSide) {
  Lattice lattice(5, 4, Boundary::kPeriodic, Boundary::kWall, 2);
  lattice.set(lattice.index(4, 1), 7);
  const SiteIndex left_of_origin_row = lattice.index(0, 1) + lattice.padded_offset({-1, 0});
  EXPECT_EQ(lattice.at(left_of_origin_row), 7u);
  EXPECT_EQ(lattice.real_site(left_of_origin_row), lattice.index(4, 1));
  // y stays walled.
  EXPECT_EQ(lattice.at(lattice.index(0, 0) + lattice.padded_offset({0, -1})), kOutsideLattice);
}

TEST(Lattice, PeriodicBothAxesCorners) {
  Lattice lattice(3, 3, Boundary::kPeriodic, Boundary::kPeriodic, 4);
  lattice.set(lattice.index(2, 2), 5);
  // (-1, -1) and (-4, -4) both alias (2, 2).
  EXPECT_EQ(lattice.at(lattice.index(0, 0) + lattice.padded_offset({-1, -1})), 5u);
  EXPECT_EQ(lattice.at(lattice.index(0, 0) + lattice.padded_offset({-4, -4})), 5u);
}

TEST(Lattice, StencilBeyondHaloIsRejected) {
  Lattice lattice(10, 10, Boundary::kWall, Boundary::kWall, 1);
  EXPECT_THROW(lattice.padded_offsets(Neighbourhood::of_order(3)), std::logic_error);
}

// The spacing is given in µm and read in m by the substrate, traction and fields (the
// ch. 2 lattice: 2.5 µm = 2.5e-6 m); nonsense is refused.
TEST(Lattice, SpacingInMicrometresAndMetres) {
  Lattice lattice(4, 3, Boundary::kWall, Boundary::kWall, 1);
  EXPECT_EQ(lattice.spacing_um(), 1.0);
  lattice.set_spacing_um(2.5);
  EXPECT_EQ(lattice.spacing_um(), 2.5);
  EXPECT_DOUBLE_EQ(lattice.spacing_m(), 2.5e-6);
  EXPECT_THROW(lattice.set_spacing_um(0.0), std::invalid_argument);
  EXPECT_THROW(lattice.set_spacing_um(-1.0), std::invalid_argument);
  EXPECT_THROW(lattice.set_spacing_um(std::numeric_limits<double>::infinity()),
               std::invalid_argument);
  EXPECT_EQ(lattice.spacing_um(), 2.5);
}

}  // namespace
}  // namespace cellmatrix
