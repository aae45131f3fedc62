#include "cellmatrix/morphometry/thickness.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cellmatrix/morphometry/morphology.hpp"

namespace cellmatrix::morphometry {

namespace {

// First r in (after, last] whose fall M(r) − M(r−1) satisfies `test`, or -1.
template <class Test>
int first_radius(const std::vector<std::int64_t>& areas, int after, Test test) {
  for (int r = after + 1; r < static_cast<int>(areas.size()); ++r) {
    if (test(static_cast<double>(areas[r] - areas[r - 1]))) return r;
  }
  return -1;
}

// The r whose area is closest to `middle` (the first of equally close ones).
double closest_radius(const std::vector<std::int64_t>& areas, double middle) {
  double best = std::numeric_limits<double>::infinity();
  double radius = 0.0;
  for (std::size_t r = 0; r < areas.size(); ++r) {
    const double distance = std::abs(static_cast<double>(areas[r]) - middle);
    if (distance < best) {
      best = distance;
      radius = static_cast<double>(r);
    }
  }
  return radius;
}

// Where the areas first fall to `middle`, linear between the radii on either side.
double crossing_radius(const std::vector<std::int64_t>& areas, double middle) {
  for (std::size_t r = 1; r < areas.size(); ++r) {
    const auto above = static_cast<double>(areas[r - 1]);
    const auto below = static_cast<double>(areas[r]);
    if (below <= middle && above > below) {
      return static_cast<double>(r - 1) + (above - middle) / (above - below);
    }
  }
  return 0.0;
}

}  // namespace

BranchThickness thickness_from_granulometry(std::vector<std::int64_t> areas,
                                            const ThicknessOptions& options) {
  BranchThickness out;
  out.opening_areas = std::move(areas);
  const auto& m = out.opening_areas;
  if (m.size() < 2 || m[0] == 0) return out;
  const double a1 = -options.fast_fall * static_cast<double>(m[0]);
  const double a2 = -options.slow_fall * static_cast<double>(m[0]);
  const int r1 = first_radius(m, 0, [&](double fall) { return fall < a1; });
  if (r1 < 0) return out;
  int r2 = first_radius(m, r1, [&](double fall) { return fall > a2; });
  if (r2 < 0) r2 = static_cast<int>(m.size()) - 1;
  const double middle = 0.5 * static_cast<double>(m[0] + m[static_cast<std::size_t>(r2 - 1)]);
  out.radius = closest_radius(m, middle);
  out.interpolated_radius = crossing_radius(m, middle);
  out.from_granulometry = true;
  out.fast_radius = r1;
  out.slow_radius = r2;
  return out;
}

double axial_radius(const BinaryImage& image) {
  double sx = 0.0, sy = 0.0;
  const auto n = static_cast<double>(image.count());
  if (n == 0.0) return 0.0;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      if (image.at(x, y)) sx += x, sy += y;
    }
  }
  const int cx = static_cast<int>(std::lround(sx / n));
  const int cy = static_cast<int>(std::lround(sy / n));
  int best = std::max(image.width(), image.height());
  for (const auto& [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
    int d = 0;
    while (image.at_or(cx + (d + 1) * dx, cy + (d + 1) * dy, false)) ++d;
    best = std::min(best, d);
  }
  return image.at(cx, cy) ? static_cast<double>(best) : 0.0;
}

BranchThickness branch_thickness(const BinaryImage& tissue, const ThicknessOptions& options) {
  const BinaryImage shape =
      options.largest_component_only ? largest_component(tissue, Adjacency::kEight) : tissue;
  BranchThickness out =
      thickness_from_granulometry(opening_areas(shape, options.max_radius), options);
  if (!out.from_granulometry) out.radius = out.interpolated_radius = axial_radius(shape);
  return out;
}

}  // namespace cellmatrix::morphometry
