#include "cellmatrix/morphometry/image.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "cellmatrix/morphometry/morphology.hpp"
#include "cellmatrix/morphometry/test_images.hpp"

namespace cellmatrix::morphometry {
namespace {

using testing::paint_rectangle;

BinaryImage random_image(int w, int h, double density, unsigned seed) {
  std::mt19937 engine(seed);
  std::bernoulli_distribution on(density);
  BinaryImage image(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) image.set(x, y, on(engine));
  }
  return image;
}

TEST(Components, DiagonalNeighboursJoinOnlyWithEightAdjacency) {
  BinaryImage image(5, 5);
  image.set(1, 1, true);
  image.set(2, 2, true);
  image.set(4, 4, true);
  EXPECT_EQ(label_components(image, Adjacency::kFour).sizes.size(), 3u);
  const ComponentLabels eight = label_components(image, Adjacency::kEight);
  ASSERT_EQ(eight.sizes.size(), 2u);
  EXPECT_EQ(eight.sizes[0], 2);
  EXPECT_EQ(eight.label[1 + 1 * 5], eight.label[2 + 2 * 5]);
}

TEST(Components, LargestComponentKeepsOnlyTheBiggest) {
  BinaryImage image(20, 10);
  paint_rectangle(image, 0, 0, 2, 2);    // 9 pixels
  paint_rectangle(image, 10, 3, 14, 7);  // 25 pixels
  const BinaryImage largest = largest_component(image, Adjacency::kEight);
  EXPECT_EQ(largest.count(), 25);
  EXPECT_TRUE(largest.at(12, 5));
  EXPECT_FALSE(largest.at(1, 1));
  EXPECT_EQ(largest_component(BinaryImage(4, 4), Adjacency::kEight).count(), 0);
}

TEST(Masks, TissueAndCellMasksFollowTheLattice) {
  CpmState state = testing::make_state(10, 8);
  const CellId a = state.add_cell(1);
  const CellId b = state.add_cell(1);
  testing::paint_cell(state, a, [](double x, double y) { return x < 3 && y < 2; });
  testing::paint_cell(state, b, [](double x, double y) { return x == 9 && y == 7; });
  EXPECT_EQ(tissue_mask(state.lattice()).count(), 7);
  const BinaryImage only_b = cell_mask(state.lattice(), b);
  EXPECT_EQ(only_b.count(), 1);
  EXPECT_TRUE(only_b.at(9, 7));
}

TEST(Morphology, LineElementsPointAlongTheirAngle) {
  const StructuringElement horizontal = line_element(5, 0.0);
  EXPECT_EQ(horizontal.size(), 5u);
  for (const PixelOffset& o : horizontal) EXPECT_EQ(o.dy, 0);
  for (const PixelOffset& o : line_element(5, 90.0)) EXPECT_EQ(o.dx, 0);
  for (const PixelOffset& o : line_element(5, 45.0)) EXPECT_EQ(o.dx, o.dy);
  for (const PixelOffset& o : line_element(5, 135.0)) EXPECT_EQ(o.dx, -o.dy);
  EXPECT_THROW(line_element(4, 0.0), std::invalid_argument);
}

TEST(Morphology, ClosingWithALineBridgesGapsAlongTheLineOnly) {
  BinaryImage image(30, 30);
  paint_rectangle(image, 2, 10, 10, 14);
  paint_rectangle(image, 14, 10, 22, 14);  // a 3-pixel gap along x
  const BinaryImage along = close(image, line_element(5, 0.0));
  EXPECT_TRUE(along.at(12, 12));
  EXPECT_EQ(label_components(along, Adjacency::kEight).sizes.size(), 1u);
  const BinaryImage across = close(image, line_element(5, 90.0));
  EXPECT_EQ(across, image);
}

TEST(Morphology, ClosingAndOpeningLeaveAShapeAtTheBorderAlone) {
  BinaryImage image(12, 12);
  paint_rectangle(image, 0, 0, 11, 4);  // touches three borders
  const StructuringElement disc = disc_element(2);
  EXPECT_EQ(close(image, disc), image);
  EXPECT_EQ(erode(image, line_element(5, 0.0)), image);  // outside counts as foreground
}

// The exact distance transform against a brute-force search over all target pixels.
TEST(Morphology, DistanceTransformIsExact) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const BinaryImage image = random_image(23, 17, 0.1 * seed, seed);
    const std::vector<std::int64_t> fast = squared_distance_to(image, true);
    for (int y = 0; y < image.height(); ++y) {
      for (int x = 0; x < image.width(); ++x) {
        std::int64_t best = kNoTarget;
        for (int v = 0; v < image.height(); ++v) {
          for (int u = 0; u < image.width(); ++u) {
            if (image.at(u, v))
              best = std::min<std::int64_t>(best, (u - x) * (u - x) + (v - y) * (v - y));
          }
        }
        ASSERT_EQ(fast[x + y * image.width()], best) << x << "," << y << " seed " << seed;
      }
    }
  }
  const std::vector<std::int64_t> none = squared_distance_to(BinaryImage(4, 3), true);
  EXPECT_TRUE(std::all_of(none.begin(), none.end(), [](auto d) { return d == kNoTarget; }));
}

// Opening by a disc from distance transforms equals erosion then dilation by the disc's
// offsets (with the border conventions of morphology.hpp).
TEST(Morphology, DiscOpeningFromDistancesEqualsBruteForce) {
  for (unsigned seed : {4u, 5u}) {
    const BinaryImage image = random_image(40, 30, 0.75, seed);
    for (int r = 0; r <= 4; ++r) {
      EXPECT_EQ(open_with_disc(image, r), open(image, disc_element(r))) << "r " << r;
    }
  }
}

TEST(Morphology, OpeningAreasOfABarFallToZeroPastItsHalfWidth) {
  BinaryImage image(60, 30);
  paint_rectangle(image, 5, 10, 54, 18);  // 50 × 9
  const std::vector<std::int64_t> areas = opening_areas(image, 6);
  EXPECT_EQ(areas[0], 450);
  EXPECT_EQ(areas[1], 450 - 4);  // B¹ (a plus) misses the four corners
  EXPECT_GT(areas[4], 400);
  EXPECT_EQ(areas[5], 0);  // a disc of radius 5 is 11 sites across
  EXPECT_TRUE(std::is_sorted(areas.rbegin(), areas.rend()));
}

}  // namespace
}  // namespace cellmatrix::morphometry
