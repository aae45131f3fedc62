#include "cellmatrix/morphometry/thickness.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "cellmatrix/morphometry/test_images.hpp"

namespace cellmatrix::morphometry {
namespace {

using testing::bar;
using testing::paint;
using testing::paint_disc;

// A bar of width w keeps (all but its corners) under openings by discs up to radius
// floor((w − 1)/2) and vanishes at the next radius, so §6.5.1's thickness is that radius.
TEST(Thickness, BarsOfKnownWidth) {
  for (int width : {5, 8, 9, 13}) {
    BinaryImage image(140, 60);
    const double centre = width % 2 == 0 ? 30.5 : 30.0;
    paint(image, bar(70.0, centre, 100.0, width - 0.5, 0.0));  // exactly `width` rows
    const BranchThickness t = branch_thickness(image);
    EXPECT_TRUE(t.from_granulometry);
    EXPECT_EQ(t.radius, (width - 1) / 2) << "width " << width;
    EXPECT_EQ(t.fast_radius, (width - 1) / 2 + 1);
    // M_A(k) is |A| less the four corners' (1 − π/4)k² and M_A(k + 1) = 0: the middle |A|/2
    // is crossed just before k + 0.5.
    EXPECT_GT(t.interpolated_radius, (width - 1) / 2 + 0.4) << "width " << width;
    EXPECT_LE(t.interpolated_radius, (width - 1) / 2 + 0.5) << "width " << width;
  }
}

// A body (disc of radius 40, wider than r_max) with four 9-wide arms: the arms go at r = 5,
// the body stays: the thickness is the arms' radius, not the body's. M_A(0 … 7) = 7217, 7209,
// 7193, 7177, 7153, 5161, 5089, 5089: r₂ = 7, the middle (7217 + 5089)/2 = 6153 lies between
// M_A(4) (1000 away) and M_A(5) (992 away, the fillets where the arms meet the body survive
// r = 5): the thesis's rule gives 5, the interpolated crossing 4.50.
TEST(Thickness, BranchesOnABodyGiveTheBranchRadius) {
  BinaryImage image(240, 240);
  paint_disc(image, 120.0, 120.0, 40.0);
  for (double angle : {0.0, 90.0, 180.0, 270.0}) {
    const double t = angle * std::numbers::pi / 180.0;
    paint(image, bar(120.0 + 70.0 * std::cos(t), 120.0 + 70.0 * std::sin(t), 60.0, 8.5, angle));
  }
  const BranchThickness t = branch_thickness(image);
  EXPECT_TRUE(t.from_granulometry);
  EXPECT_EQ(t.fast_radius, 5);
  EXPECT_EQ(t.radius, 5.0);
  EXPECT_NEAR(t.interpolated_radius, 4.5, 0.05);
  ASSERT_EQ(t.opening_areas.size(), 31u);
  EXPECT_LT(t.opening_areas[5], t.opening_areas[0] - 4 * 60 * 8);  // the arms are gone
}

// Without branches M_A hardly falls up to r_max = 30 for a disc of radius 50, so the thesis's
// fallback applies: the shortest axial distance from the centre to the medium, 50.
TEST(Thickness, UnbranchedAggregateFallsBackToItsAxialRadius) {
  BinaryImage image(140, 140);
  paint_disc(image, 70.0, 70.0, 50.0);
  const BranchThickness t = branch_thickness(image);
  EXPECT_FALSE(t.from_granulometry);
  EXPECT_EQ(t.radius, 50.0);
  EXPECT_EQ(t.interpolated_radius, 50.0);
  EXPECT_EQ(axial_radius(image), 50.0);
}

TEST(Thickness, RuleOnAGivenGranulometry) {
  // Flat, a fall of 60 % between r = 3 and 4, flat again: r₁ = 4, r₂ = 5, middle (100 + 40)/2
  // = 70 is closest to M(3) = 98.
  const std::vector<std::int64_t> areas{100, 100, 99, 98, 40, 40, 40, 39};
  ThicknessOptions o;
  o.max_radius = 7;
  const BranchThickness t = thickness_from_granulometry(areas, o);
  EXPECT_EQ(t.fast_radius, 4);
  EXPECT_EQ(t.slow_radius, 5);
  EXPECT_EQ(t.radius, 3.0);
  EXPECT_NEAR(t.interpolated_radius, 3.0 + 28.0 / 58.0, 1e-12);  // M = 70 between 98 and 40
  EXPECT_FALSE(thickness_from_granulometry({100, 100, 99, 99}, o).from_granulometry);
}

}  // namespace
}  // namespace cellmatrix::morphometry
