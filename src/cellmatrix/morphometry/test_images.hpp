// Test support (header-only, used by the morphometry tests only): shapes painted into images
// and lattices.
#pragma once

#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

#include "cellmatrix/cpm/cpm_state.hpp"
#include "cellmatrix/morphometry/image.hpp"

namespace cellmatrix::morphometry::testing {

// Sets every pixel (x, y) for which inside(x, y) holds.
inline void paint(BinaryImage& image, const std::function<bool(double, double)>& inside) {
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      if (inside(x, y)) image.set(x, y, true);
    }
  }
}

inline void paint_rectangle(BinaryImage& image, int x0, int y0, int x1, int y1) {
  paint(image, [=](double x, double y) { return x >= x0 && x <= x1 && y >= y0 && y <= y1; });
}

inline void paint_disc(BinaryImage& image, double cx, double cy, double r) {
  paint(image,
        [=](double x, double y) { return (x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r; });
}

// The ellipse with semi-axes a (along angle_deg) and b around (cx, cy).
inline std::function<bool(double, double)> ellipse(double cx, double cy, double a, double b,
                                                   double angle_deg) {
  const double t = angle_deg * std::numbers::pi / 180.0;
  return [=](double x, double y) {
    const double u = (x - cx) * std::cos(t) + (y - cy) * std::sin(t);
    const double v = -(x - cx) * std::sin(t) + (y - cy) * std::cos(t);
    return (u / a) * (u / a) + (v / b) * (v / b) <= 1.0;
  };
}

// A bar of `width` along angle_deg through (cx, cy), `length` long.
inline std::function<bool(double, double)> bar(double cx, double cy, double length, double width,
                                               double angle_deg) {
  const double t = angle_deg * std::numbers::pi / 180.0;
  return [=](double x, double y) {
    const double u = (x - cx) * std::cos(t) + (y - cy) * std::sin(t);
    const double v = -(x - cx) * std::sin(t) + (y - cy) * std::cos(t);
    return std::abs(u) <= 0.5 * length && std::abs(v) <= 0.5 * width;
  };
}

// An empty CPM state with one cell kind (target area 50).
inline CpmState make_state(int width, int height, Boundary bx = Boundary::kWall,
                           Boundary by = Boundary::kWall) {
  Lattice lattice(width, height, bx, by, 2);
  CellRegistry cells({{"medium", 0.0}, {"cell", 50.0}}, bx == Boundary::kPeriodic ? width : 0,
                     by == Boundary::kPeriodic ? height : 0);
  return CpmState(std::move(lattice), std::move(cells), Neighbourhood::of_order(1));
}

// Gives every site with inside(x, y) (and now medium) to `cell`.
inline void paint_cell(CpmState& state, CellId cell,
                       const std::function<bool(double, double)>& inside) {
  for (int y = 0; y < state.lattice().height(); ++y) {
    for (int x = 0; x < state.lattice().width(); ++x) {
      const SiteIndex site = state.lattice().index(x, y);
      if (inside(x, y) && state.cell_at(site) == kMediumCell) state.copy_site(site, cell);
    }
  }
}

}  // namespace cellmatrix::morphometry::testing
