#include "cellmatrix/morphometry/alignment.hpp"

#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>

namespace cellmatrix::morphometry {

namespace {

// Angle in [0, 180).
double axial(double degrees) {
  double a = std::fmod(degrees, 180.0);
  if (a < 0.0) a += 180.0;
  return a >= 180.0 ? a - 180.0 : a;
}

}  // namespace

bool has_pair_triangle(const CellShape& first, const CellShape& second) {
  return first.centroid_x != second.centroid_x || first.centroid_y != second.centroid_y;
}

PairTriangle pair_triangle(const CellShape& first, const CellShape& second) {
  const double dx = second.centroid_x - first.centroid_x;
  const double dy = second.centroid_y - first.centroid_y;
  if (!has_pair_triangle(first, second))
    throw std::invalid_argument("pair_triangle: equal centroids");
  const double baseline = std::atan2(dy, dx) * 180.0 / std::numbers::pi;
  const double phi_a = axial(first.orientation_deg - baseline);
  const double phi_b = axial(second.orientation_deg - baseline);
  if (phi_a < phi_b) return {phi_a, 180.0 - phi_b, phi_b - phi_a};
  if (phi_a > phi_b) return {180.0 - phi_a, phi_b, phi_a - phi_b};
  return {phi_a, 180.0 - phi_a, 0.0};
}

bool head_to_tail_obtuse(const CellShape& first, const CellShape& second) {
  return pair_triangle(first, second).at_crossing >= 90.0;
}

bool head_to_tail_triangle(const CellShape& first, const CellShape& second) {
  const PairTriangle t = pair_triangle(first, second);
  if (t.at_crossing >= 90.0) return true;             // case 2
  return std::max(t.at_first, t.at_second) >= 135.0;  // case 4 (else 1 or 3)
}

bool head_to_tail(const CellShape& first, const CellShape& second, AlignmentRule rule) {
  return rule == AlignmentRule::kObtuseAngle ? head_to_tail_obtuse(first, second)
                                             : head_to_tail_triangle(first, second);
}

double head_to_tail_fraction(std::span<const ContactPair> pairs, std::span<const CellShape> shapes,
                             AlignmentRule rule) {
  std::int64_t aligned = 0;
  std::int64_t counted = 0;
  for (const ContactPair& p : pairs) {
    const CellShape& a = shapes[p.first];
    const CellShape& b = shapes[p.second];
    if (!has_pair_triangle(a, b)) continue;
    aligned += head_to_tail(a, b, rule) ? 1 : 0;
    ++counted;
  }
  return counted > 0 ? static_cast<double>(aligned) / static_cast<double>(counted) : 0.0;
}

}  // namespace cellmatrix::morphometry
