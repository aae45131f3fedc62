#include "cellmatrix/morphometry/skeleton.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "cellmatrix/morphometry/test_images.hpp"

namespace cellmatrix::morphometry {
namespace {

using testing::bar;
using testing::paint;

int neighbours(const BinaryImage& image, int x, int y) {
  int n = 0;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) n += (dx || dy) && image.at_or(x + dx, y + dy, false) ? 1 : 0;
  }
  return n;
}

// The skeleton lies inside the shape and keeps its number of 8-components.
void expect_thin_skeleton_of(const BinaryImage& shape, const BinaryImage& skeleton) {
  for (int y = 0; y < shape.height(); ++y) {
    for (int x = 0; x < shape.width(); ++x) {
      if (skeleton.at(x, y)) {
        EXPECT_TRUE(shape.at(x, y)) << x << "," << y;
      }
    }
  }
  EXPECT_EQ(label_components(skeleton, Adjacency::kEight).sizes.size(),
            label_components(shape, Adjacency::kEight).sizes.size());
}

// Zhang–Suen thins a w-wide bar of length L to its centre line, which stops about w/2 short
// of each end (the medial axis of a rectangle reaches its short sides only through the
// diagonal corner branches, which thinning does not keep for thin bars). So one branch of
// length within [L − w − 2, L]; the 2-site slack covers the rounding of each end.
TEST(Skeleton, StraightBarIsOneBranchAlongItsAxis) {
  for (double angle : {0.0, 90.0, 45.0, 30.0}) {
    BinaryImage image(120, 120);
    const double length = 80.0, width = 7.0;
    paint(image, bar(60.0, 60.0, length, width, angle));
    const BinaryImage skeleton = skeletonise(image);
    expect_thin_skeleton_of(image, skeleton);
    const SkeletonGraph graph = skeleton_graph(skeleton);
    ASSERT_EQ(graph.branches.size(), 1u) << "angle " << angle;
    EXPECT_EQ(graph.junctions, 0);
    EXPECT_EQ(graph.end_points, 2);
    EXPECT_GE(graph.branches[0].length, length - width - 2.0) << "angle " << angle;
    EXPECT_LE(graph.branches[0].length, length) << "angle " << angle;
    EXPECT_TRUE(graph.branches[0].terminal);
  }
}

// A plus of two 7-wide bars of length 81: one junction, four arms each reaching from the
// centre to about w/2 short of the bar's end: (81 − 1)/2 − 7/2 = 36.5, within ±2.5.
TEST(Skeleton, PlusShapeHasFourArmsAroundOneJunction) {
  BinaryImage image(120, 120);
  paint(image, bar(60.0, 60.0, 81.0, 7.0, 0.0));
  paint(image, bar(60.0, 60.0, 81.0, 7.0, 90.0));
  const BinaryImage skeleton = skeletonise(image);
  expect_thin_skeleton_of(image, skeleton);
  const SkeletonGraph graph = skeleton_graph(skeleton);
  EXPECT_EQ(graph.junctions, 1);
  EXPECT_EQ(graph.end_points, 4);
  ASSERT_EQ(graph.branches.size(), 4u);
  for (const SkeletonBranch& b : graph.branches) {
    EXPECT_NEAR(b.length, 36.5, 2.5);
    EXPECT_TRUE(b.terminal);
  }
  const BranchStatistics stats = branch_statistics(graph);
  EXPECT_EQ(stats.count, 4);
  EXPECT_NEAR(stats.total_length, 4 * 36.5, 4 * 2.5);
}

// A Y: three 7-wide arms of length 40 from a common centre at 90°, 210° and 330°. Each branch
// runs from the junction (within a few sites of the centre) to about w/2 short of the arm's
// end: 40 − 3.5 = 36.5, ± 4 for the junction's offset and the end's rounding.
TEST(Skeleton, YShapeHasThreeBranches) {
  BinaryImage image(120, 120);
  for (double angle : {90.0, 210.0, 330.0}) {
    const double t = angle * std::numbers::pi / 180.0;
    paint(image, bar(60.0 + 20.0 * std::cos(t), 60.0 + 20.0 * std::sin(t), 40.0, 7.0, angle));
  }
  const BinaryImage skeleton = skeletonise(image);
  expect_thin_skeleton_of(image, skeleton);
  const SkeletonGraph graph = skeleton_graph(skeleton);
  EXPECT_EQ(graph.junctions, 1);
  EXPECT_EQ(graph.end_points, 3);
  ASSERT_EQ(graph.branches.size(), 3u);
  for (const SkeletonBranch& b : graph.branches) EXPECT_NEAR(b.length, 36.5, 4.0);
}

// A ring thins to a closed loop near its mid radius 22. An 8-connected path along a line at
// angle θ ∈ [0°, 45°] is measured as cos θ + (√2 − 1) sin θ times its true length (exact on
// the axes and diagonals, 8.2 % long at 22.5°), (8/π)(√2 − 1) = 1.0548 times on average around
// a circle; ±3 % covers the ±0.5-site uncertainty of the loop's radius.
TEST(Skeleton, RingIsOneLoop) {
  BinaryImage image(80, 80);
  paint(image, [](double x, double y) {
    const double r2 = (x - 40) * (x - 40) + (y - 40) * (y - 40);
    return r2 <= 25.0 * 25.0 && r2 > 19.0 * 19.0;
  });
  const BinaryImage skeleton = skeletonise(image);
  expect_thin_skeleton_of(image, skeleton);
  const SkeletonGraph graph = skeleton_graph(skeleton);
  ASSERT_EQ(graph.branches.size(), 1u);
  EXPECT_TRUE(graph.branches[0].loop);
  EXPECT_EQ(graph.junctions, 0);
  const double expected =
      2.0 * std::numbers::pi * 22.0 * 8.0 / std::numbers::pi * (std::numbers::sqrt2 - 1.0);
  EXPECT_NEAR(graph.branches[0].length, expected, 0.03 * expected);
}

TEST(Skeleton, PixelsOfABranchHaveTwoNeighbours) {
  BinaryImage image(120, 120);
  paint(image, testing::ellipse(60.0, 60.0, 45.0, 12.0, 20.0));
  paint(image, bar(60.0, 80.0, 9.0, 40.0, 0.0));
  const BinaryImage skeleton = skeletonise(image);
  expect_thin_skeleton_of(image, skeleton);
  const SkeletonGraph graph = skeleton_graph(skeleton);
  for (const SkeletonBranch& b : graph.branches) {
    for (std::size_t i = 1; i + 1 < b.pixels.size(); ++i) {
      EXPECT_EQ(neighbours(skeleton, b.pixels[i].dx, b.pixels[i].dy), 2);
    }
  }
}

// A 60 × 9 bar with a 4-site bump on one side: the bump's spur is shorter than 8 sites and
// goes; the two halves of the bar's branch join again into one.
TEST(Skeleton, PruningRemovesShortSpursOnly) {
  BinaryImage image(100, 60);
  paint(image, bar(50.0, 30.0, 60.0, 9.0, 0.0));
  paint(image, bar(50.0, 36.0, 5.0, 7.0, 0.0));  // a bump of 2–3 sites above the bar
  paint(image, bar(50.0, 38.0, 3.0, 3.0, 0.0));
  const BinaryImage skeleton = skeletonise(image);
  const SkeletonGraph before = skeleton_graph(skeleton);
  ASSERT_GE(before.branches.size(), 3u);
  const SkeletonGraph after = skeleton_graph(prune_spurs(skeleton, 8.0));
  ASSERT_EQ(after.branches.size(), 1u);
  EXPECT_NEAR(after.branches[0].length, 60.0 - 9.0, 3.0);
  // A threshold below every branch keeps them all.
  EXPECT_EQ(skeleton_graph(prune_spurs(skeleton, 1.0)).branches.size(), before.branches.size());
}

TEST(Skeleton, BranchLengthsOfTheTissueUseItsLargestComponent) {
  BinaryImage image(120, 120);
  paint(image, bar(60.0, 60.0, 81.0, 7.0, 0.0));
  paint(image, bar(60.0, 60.0, 81.0, 7.0, 90.0));
  paint(image, bar(10.0, 10.0, 15.0, 5.0, 0.0));  // a detached piece
  const BranchStatistics stats = branch_lengths(image);
  EXPECT_EQ(stats.count, 4);
  EXPECT_EQ(stats.junctions, 1);
  EXPECT_NEAR(stats.mean_length, 36.5, 2.5);
  SkeletonOptions all;
  all.largest_component_only = false;
  EXPECT_EQ(branch_lengths(image, all).count, 5);
}

// The thesis's disc-removal length (§6.4.4) on hand-drawn skeletons, where every count is
// known. An isolated axial line of n pixels: the discs of radius 1 around its two end points
// take two pixels at each end, the remaining n − 4 are loose, and 2w = 2 is added: n − 2.
TEST(SkeletonRemovalLength, AxialLineIsItsPixelsLessTwo) {
  BinaryImage skeleton(40, 5);
  for (int x = 5; x < 26; ++x) skeleton.set(x, 2, true);  // 21 pixels
  const SkeletonGraph graph = skeleton_graph(skeleton);
  ASSERT_EQ(graph.branches.size(), 1u);
  EXPECT_DOUBLE_EQ(disc_removal_length(skeleton, graph.branches[0]), 19.0);
}

// A diagonal line of n pixels: the disc of radius 1 holds only the end pixel itself (its
// diagonal neighbour is √2 away), so n − 2 are loose and the length is n — pixels counted one
// each, 1/√2 of the polyline length (n − 1)·√2 that branch.length reports.
TEST(SkeletonRemovalLength, DiagonalLineCountsPixelsNotDistance) {
  BinaryImage skeleton(30, 30);
  for (int i = 3; i < 23; ++i) skeleton.set(i, i, true);  // 20 pixels
  const SkeletonGraph graph = skeleton_graph(skeleton);
  ASSERT_EQ(graph.branches.size(), 1u);
  EXPECT_DOUBLE_EQ(disc_removal_length(skeleton, graph.branches[0]), 20.0);
  EXPECT_NEAR(graph.branches[0].length, 19.0 * std::numbers::sqrt2, 1e-9);
}

// A plus of two axial lines crossing at (30, 30): the junction cluster is the centre and its
// four axial neighbours. Each arm runs from a cluster pixel, e.g. (31, 30), to its end point
// (60, 30): 30 pixels. Radius 1 takes (31, 30), (32, 30) (and the centre) at the junction and
// (59, 30), (60, 30) at the tip; the 26 pixels (33 … 58, 30) are loose: 26 + 2 = 28.
TEST(SkeletonRemovalLength, PlusArmsComeLooseAtRadiusOne) {
  BinaryImage skeleton(61, 61);
  for (int i = 0; i <= 60; ++i) {
    skeleton.set(i, 30, true);
    skeleton.set(30, i, true);
  }
  const SkeletonGraph graph = skeleton_graph(skeleton);
  ASSERT_EQ(graph.branches.size(), 4u);
  for (const SkeletonBranch& b : graph.branches) {
    EXPECT_DOUBLE_EQ(disc_removal_length(skeleton, b), 28.0);
  }
  EXPECT_DOUBLE_EQ(branch_statistics(skeleton, graph).mean_removal_length, 28.0);
}

// Two junctions joined by a bridge (an H on its side, bridge y = 30 from x = 20 to 60): each
// junction cluster is (20 or 60, 29 … 31) with the bridge's first pixel, so the bridge branch
// runs (21 … 59, 30), 39 pixels. Radius 1 takes 2 of them at each end; the 35 left are loose
// (no arm pixel touches them): 35 + 2 = 37, against 40 between the junction centres.
TEST(SkeletonRemovalLength, BridgeBetweenTwoJunctions) {
  BinaryImage skeleton(80, 60);
  for (int x = 20; x <= 60; ++x) skeleton.set(x, 30, true);  // the bridge
  for (int y = 10; y <= 50; ++y) {
    skeleton.set(20, y, true);
    skeleton.set(60, y, true);
  }
  const SkeletonGraph graph = skeleton_graph(skeleton);
  ASSERT_EQ(graph.junctions, 2);
  const auto bridge = std::find_if(graph.branches.begin(), graph.branches.end(),
                                   [](const SkeletonBranch& b) { return !b.terminal; });
  ASSERT_NE(bridge, graph.branches.end());
  EXPECT_DOUBLE_EQ(disc_removal_length(skeleton, *bridge), 37.0);
}

// The measure on a painted tissue: branch_lengths computes it only when asked, and for the
// plus of 7-wide bars it agrees with the polyline arms (axial, 36.5 ± 2.5) within 3 sites.
TEST(SkeletonRemovalLength, TissueMeasureIsOptIn) {
  BinaryImage image(120, 120);
  paint(image, bar(60.0, 60.0, 81.0, 7.0, 0.0));
  paint(image, bar(60.0, 60.0, 81.0, 7.0, 90.0));
  EXPECT_EQ(branch_lengths(image).mean_removal_length, 0.0);
  SkeletonOptions options;
  options.removal_length = true;
  const BranchStatistics stats = branch_lengths(image, options);
  EXPECT_NEAR(stats.mean_removal_length, stats.mean_length, 3.0);
}

// Zhang & Suen's algorithm as published: every sub-iteration scans the whole image. The
// library visits only the border; both must remove the same pixels.
BinaryImage thinning_by_full_scan(BinaryImage image) {
  const int ring[8][2] = {{0, 1}, {1, 1}, {1, 0}, {1, -1}, {0, -1}, {-1, -1}, {-1, 0}, {-1, 1}};
  for (bool changed = true; changed;) {
    changed = false;
    for (const bool first : {true, false}) {
      std::vector<std::pair<int, int>> removable;
      for (int y = 0; y < image.height(); ++y) {
        for (int x = 0; x < image.width(); ++x) {
          if (!image.at(x, y)) continue;
          bool p[8];
          int b = 0, a = 0;
          for (int i = 0; i < 8; ++i)
            b += (p[i] = image.at_or(x + ring[i][0], y + ring[i][1], false));
          for (int i = 0; i < 8; ++i) a += !p[i] && p[(i + 1) % 8];
          const bool keep = first ? (p[0] && p[2] && p[4]) || (p[2] && p[4] && p[6])
                                  : (p[0] && p[2] && p[6]) || (p[0] && p[4] && p[6]);
          if (b >= 2 && b <= 6 && a == 1 && !keep) removable.emplace_back(x, y);
        }
      }
      for (const auto& [x, y] : removable) image.set(x, y, false);
      changed = changed || !removable.empty();
    }
  }
  return image;
}

// Ragged blobs with holes, touching the image edges, like a CPM tissue's outline.
TEST(Skeleton, ThinningMatchesTheFullScanAlgorithm) {
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    BinaryImage blob(61, 47);
    std::uint64_t state = seed * 0x9E3779B97F4A7C15ull;
    const auto next = [&] {
      state ^= state << 13, state ^= state >> 7, state ^= state << 17;
      return state;
    };
    for (int disc = 0; disc < 12; ++disc) {
      const int cx = static_cast<int>(next() % 61), cy = static_cast<int>(next() % 47);
      const int r = 3 + static_cast<int>(next() % 9);
      for (int y = 0; y < 47; ++y) {
        for (int x = 0; x < 61; ++x) {
          if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r) blob.set(x, y, true);
        }
      }
    }
    for (int n = 0; n < 300; ++n) {  // holes and specks
      blob.set(static_cast<int>(next() % 61), static_cast<int>(next() % 47), next() % 2 == 0);
    }
    const BinaryImage expected = thinning_by_full_scan(blob);
    EXPECT_EQ(zhang_suen_thinning(blob), expected) << "seed " << seed;
    EXPECT_LT(expected.count(), blob.count() / 2);  // it did thin
  }
}

}  // namespace
}  // namespace cellmatrix::morphometry
