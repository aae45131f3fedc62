#include "cellmatrix/morphometry/alignment.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace cellmatrix::morphometry {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Two cells 10 sites apart along `baseline` (degrees), with axes at φ_A and φ_B measured from
// the baseline.
std::pair<CellShape, CellShape> pair_at(double phi_a, double phi_b, double baseline = 0.0) {
  CellShape a, b;
  a.centroid_x = 3.0;
  a.centroid_y = -2.0;
  b.centroid_x = a.centroid_x + 10.0 * std::cos(baseline * kDeg);
  b.centroid_y = a.centroid_y + 10.0 * std::sin(baseline * kDeg);
  a.orientation_deg = std::fmod(phi_a + baseline + 360.0, 180.0);
  b.orientation_deg = std::fmod(phi_b + baseline + 360.0, 180.0);
  return {a, b};
}

// The triangle's angles by brute force: intersect the two lines, measure the angles between
// the vectors at each vertex.
PairTriangle triangle_by_intersection(const CellShape& a, const CellShape& b) {
  const double ux = std::cos(a.orientation_deg * kDeg), uy = std::sin(a.orientation_deg * kDeg);
  const double vx = std::cos(b.orientation_deg * kDeg), vy = std::sin(b.orientation_deg * kDeg);
  const double wx = b.centroid_x - a.centroid_x, wy = b.centroid_y - a.centroid_y;
  const double det = -ux * vy + uy * vx;  // solve a + s·u = b + t·v
  const double s = (-wx * vy + wy * vx) / det;
  const double cx = a.centroid_x + s * ux, cy = a.centroid_y + s * uy;
  const auto angle = [](double px, double py, double qx, double qy) {
    return std::acos(std::clamp((px * qx + py * qy) / std::hypot(px, py) / std::hypot(qx, qy), -1.0,
                                1.0)) /
           kDeg;
  };
  return {angle(wx, wy, cx - a.centroid_x, cy - a.centroid_y),
          angle(-wx, -wy, cx - b.centroid_x, cy - b.centroid_y),
          angle(a.centroid_x - cx, a.centroid_y - cy, b.centroid_x - cx, b.centroid_y - cy)};
}

TEST(PairTriangle, AnglesMatchTheIntersectionGeometry) {
  std::mt19937 engine(5);
  std::uniform_real_distribution<double> angle(0.0, 180.0), where(-20.0, 20.0);
  for (int i = 0; i < 1000; ++i) {
    CellShape a, b;
    a.centroid_x = where(engine);
    a.centroid_y = where(engine);
    b.centroid_x = where(engine);
    b.centroid_y = where(engine);
    a.orientation_deg = angle(engine);
    b.orientation_deg = angle(engine);
    const PairTriangle t = pair_triangle(a, b);
    if (t.at_crossing < 0.5) continue;  // nearly parallel: the intersection is ill-conditioned
    const PairTriangle reference = triangle_by_intersection(a, b);
    EXPECT_NEAR(t.at_first, reference.at_first, 1e-6);
    EXPECT_NEAR(t.at_second, reference.at_second, 1e-6);
    EXPECT_NEAR(t.at_crossing, reference.at_crossing, 1e-6);
    EXPECT_NEAR(t.at_first + t.at_second + t.at_crossing, 180.0, 1e-9);
  }
}

struct AlignmentCase {
  double phi_a, phi_b;
  bool obtuse, triangle;
  const char* what;
};

// Each configuration at several baselines and with the cells swapped: both rules depend only
// on the configuration.
TEST(HeadToTail, BothRulesOnConstructedConfigurations) {
  const AlignmentCase cases[] = {
      {60.0, 100.0, false, false, "case 1: θ = 60, 80, 40"},
      {30.0, 150.0, true, true, "case 2: axes meet between the cells, θ₃ = 120"},
      {10.0, 170.0, true, true, "head-to-tail, axes crossing between the cells"},
      {10.0, 60.0, false, false, "case 3: θ₂ = 120"},
      {10.0, 20.0, false, true, "case 4: θ₂ = 160, axes crossing beyond the cells"},
      {0.0, 0.0, false, true, "collinear"},
      {90.0, 90.0, false, false, "side by side, parallel (θ₂ = 90, case 3)"},
      {80.0, 100.0, false, false, "side by side, converging"},
  };
  for (const AlignmentCase& c : cases) {
    for (double baseline : {0.0, 37.0, 90.0, 200.0}) {
      const auto [a, b] = pair_at(c.phi_a, c.phi_b, baseline);
      EXPECT_EQ(head_to_tail_obtuse(a, b), c.obtuse) << c.what << " at " << baseline;
      EXPECT_EQ(head_to_tail_triangle(a, b), c.triangle) << c.what << " at " << baseline;
      EXPECT_EQ(head_to_tail_obtuse(b, a), c.obtuse) << c.what << " swapped";
      EXPECT_EQ(head_to_tail_triangle(b, a), c.triangle) << c.what << " swapped";
    }
  }
  EXPECT_THROW(pair_triangle(CellShape{}, CellShape{}), std::invalid_argument);
}

// The thesis: "about one fourth of the angles α were obtuse, corresponding to the expected
// value for uncorrelated cell orientations". 1e5 random pairs: binomial sd 0.0014, so ±0.006
// is a 4-sd band.
TEST(HeadToTail, UncorrelatedOrientationsAreObtuseAQuarterOfTheTime) {
  std::mt19937 engine(11);
  std::uniform_real_distribution<double> angle(0.0, 180.0);
  int obtuse = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const auto [a, b] = pair_at(angle(engine), angle(engine), angle(engine));
    obtuse += head_to_tail_obtuse(a, b) ? 1 : 0;
  }
  EXPECT_NEAR(static_cast<double>(obtuse) / n, 0.25, 0.006);
}

TEST(HeadToTail, FractionOverContactingPairs) {
  std::vector<CellShape> shapes(4);
  std::tie(shapes[1], shapes[2]) = pair_at(10.0, 170.0);  // aligned by both rules
  shapes[3] = shapes[2];
  shapes[3].centroid_y += 10.0;  // 3 sits above 2 with the same axis: side by side
  const std::vector<ContactPair> pairs{{1, 2, 4}, {2, 3, 2}};
  EXPECT_DOUBLE_EQ(head_to_tail_fraction(pairs, shapes, AlignmentRule::kObtuseAngle), 0.5);
  EXPECT_DOUBLE_EQ(head_to_tail_fraction(pairs, shapes, AlignmentRule::kTriangle), 0.5);
  EXPECT_DOUBLE_EQ(head_to_tail_fraction({}, shapes, AlignmentRule::kTriangle), 0.0);
}

}  // namespace
}  // namespace cellmatrix::morphometry
