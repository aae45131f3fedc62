#include "cellmatrix/morphometry/compactness.hpp"

#include <boost/geometry.hpp>
#include <boost/geometry/geometries/multi_point.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>

namespace cellmatrix::morphometry {

namespace {

namespace bg = boost::geometry;
using Point = bg::model::d2::point_xy<double>;

// The outer corners of the first and last foreground square of every row.
bg::model::multi_point<Point> row_end_corners(const BinaryImage& image) {
  bg::model::multi_point<Point> corners;
  for (int y = 0; y < image.height(); ++y) {
    int first = -1;
    int last = -1;
    for (int x = 0; x < image.width(); ++x) {
      if (!image.at(x, y)) continue;
      if (first < 0) first = x;
      last = x;
    }
    if (first < 0) continue;
    for (const double cy : {y - 0.5, y + 0.5}) {
      bg::append(corners, Point(first - 0.5, cy));
      bg::append(corners, Point(last + 0.5, cy));
    }
  }
  return corners;
}

}  // namespace

double convex_hull_area(const BinaryImage& image) {
  const auto corners = row_end_corners(image);
  if (corners.empty()) return 0.0;
  bg::model::polygon<Point> hull;
  bg::convex_hull(corners, hull);
  return bg::area(hull);
}

double compactness(const BinaryImage& image, Adjacency adjacency) {
  const BinaryImage largest = largest_component(image, adjacency);
  const double hull = convex_hull_area(largest);
  return hull > 0.0 ? static_cast<double>(largest.count()) / hull : 0.0;
}

double tissue_compactness(const Lattice& lattice, Adjacency adjacency) {
  return compactness(tissue_mask(lattice), adjacency);
}

}  // namespace cellmatrix::morphometry
