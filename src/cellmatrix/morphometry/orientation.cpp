#include "cellmatrix/morphometry/orientation.hpp"

#include <cmath>
#include <numbers>

#include "cellmatrix/morphometry/morphology.hpp"

namespace cellmatrix::morphometry {

namespace {

double radians(double degrees) {
  return degrees * std::numbers::pi / 180.0;
}

// Row prefix sums of cos 2φ and sin 2φ of the cell at each site (0 on the medium), so that
// the sum over a run of sites in a row costs two subtractions.
class DoubledAngleSums {
 public:
  DoubledAngleSums(const Lattice& lattice, std::span<const CellShape> shapes)
      : width_(lattice.width()),
        cos_(static_cast<std::size_t>(width_ + 1) * lattice.height(), 0.0),
        sin_(cos_.size(), 0.0),
        present_(shapes.size(), false) {
    for (int y = 0; y < lattice.height(); ++y) {
      for (int x = 0; x < width_; ++x) {
        const CellId c = lattice.at(x, y);
        double cs = 0.0, sn = 0.0;
        if (c != kMediumCell && c < shapes.size()) {
          const double twice = 2.0 * radians(shapes[c].orientation_deg);
          cs = std::cos(twice);
          sn = std::sin(twice);
          present_[c] = true;
        }
        cos_[slot(x + 1, y)] = cos_[slot(x, y)] + cs;
        sin_[slot(x + 1, y)] = sin_[slot(x, y)] + sn;
      }
    }
  }

  // Whether the cell has a site on the lattice.
  bool present(std::size_t cell) const { return present_[cell]; }

  // Adds the sums over sites x0 … x1 (inclusive, within the row) of row y.
  void add_run(int y, int x0, int x1, double& c, double& s) const {
    c += cos_[slot(x1 + 1, y)] - cos_[slot(x0, y)];
    s += sin_[slot(x1 + 1, y)] - sin_[slot(x0, y)];
  }

 private:
  std::size_t slot(int x, int y) const {
    return static_cast<std::size_t>(x) + static_cast<std::size_t>(y) * (width_ + 1);
  }
  int width_;
  std::vector<double> cos_;
  std::vector<double> sin_;
  std::vector<bool> present_;
};

double wrap(double coordinate, int period) {
  const double w = std::fmod(coordinate, period);
  return w < 0.0 ? w + period : w;
}

// Adds the sites x with |x − cx| < half of row y (minimum image on a periodic axis).
void add_row(const DoubledAngleSums& sums, const Lattice& lattice, int y, double cx, double half,
             double& c, double& s) {
  const int w = lattice.width();
  int x0 = static_cast<int>(std::floor(cx - half)) + 1;
  int x1 = static_cast<int>(std::ceil(cx + half)) - 1;
  if (lattice.boundary_x() == Boundary::kWall) {
    x0 = std::max(x0, 0);
    x1 = std::min(x1, w - 1);
    if (x0 <= x1) sums.add_run(y, x0, x1, c, s);
    return;
  }
  if (x1 - x0 + 1 >= w) {
    sums.add_run(y, 0, w - 1, c, s);
    return;
  }
  const int shift = static_cast<int>(std::floor(static_cast<double>(x0) / w)) * w;
  x0 -= shift;
  x1 -= shift;
  if (x1 < w) {
    sums.add_run(y, x0, x1, c, s);
  } else {
    sums.add_run(y, x0, w - 1, c, s);
    sums.add_run(y, 0, x1 - w, c, s);
  }
}

// Σ cos 2φ, Σ sin 2φ over the sites within `radius` of (cx, cy).
std::pair<double, double> disc_sums(const DoubledAngleSums& sums, const Lattice& lattice, double cx,
                                    double cy, double radius) {
  const bool periodic_y = lattice.boundary_y() == Boundary::kPeriodic;
  const int h = lattice.height();
  if (lattice.boundary_x() == Boundary::kPeriodic) cx = wrap(cx, lattice.width());
  if (periodic_y) cy = wrap(cy, h);
  double c = 0.0, s = 0.0;
  for (int y = 0; y < h; ++y) {
    double dy = y - cy;
    if (periodic_y) dy -= h * std::round(dy / h);
    const double rest = radius * radius - dy * dy;
    if (rest <= 0.0) continue;
    add_row(sums, lattice, y, cx, std::sqrt(rest), c, s);
  }
  return {c, s};
}

}  // namespace

std::vector<CellShape> cell_shapes(const CellRegistry& cells) {
  std::vector<CellShape> shapes(cells.cell_count());
  for (CellId c = 1; c < cells.cell_count(); ++c) shapes[c] = cells.shape(c);
  return shapes;
}

double mean_orientation_deg(std::span<const double> orientations_deg,
                            std::span<const double> weights, double* coherence) {
  double c = 0.0, s = 0.0, total = 0.0;
  for (std::size_t i = 0; i < orientations_deg.size(); ++i) {
    const double w = weights.empty() ? 1.0 : weights[i];
    c += w * std::cos(2.0 * radians(orientations_deg[i]));
    s += w * std::sin(2.0 * radians(orientations_deg[i]));
    total += w;
  }
  if (coherence != nullptr) *coherence = total > 0.0 ? std::hypot(c, s) / total : 0.0;
  if (total == 0.0) return 0.0;
  double angle = 0.5 * std::atan2(s, c) * 180.0 / std::numbers::pi;
  if (angle < 0.0) angle += 180.0;
  return angle >= 180.0 ? angle - 180.0 : angle;
}

double order_parameter(const Lattice& lattice, std::span<const CellShape> shapes, double radius) {
  const DoubledAngleSums sums(lattice, shapes);
  double total = 0.0;
  int cells = 0;
  for (std::size_t id = 1; id < shapes.size(); ++id) {
    const CellShape& shape = shapes[id];
    if (!sums.present(id)) continue;
    const auto [c, s] = disc_sums(sums, lattice, shape.centroid_x, shape.centroid_y, radius);
    const double norm = std::hypot(c, s);
    if (norm == 0.0) continue;
    const double twice = 2.0 * radians(shape.orientation_deg);
    total += (c * std::cos(twice) + s * std::sin(twice)) / norm;  // cos 2(φ − n)
    ++cells;
  }
  return cells > 0 ? total / cells : 0.0;
}

double global_order_parameter(const Lattice& lattice, std::span<const CellShape> shapes) {
  return order_parameter(lattice, shapes, std::hypot(lattice.width(), lattice.height()) + 1.0);
}

CellShape image_shape(const BinaryImage& image) {
  CellMoments m;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      if (!image.at(x, y)) continue;
      m.area += 1;
      m.sum_x += x;
      m.sum_y += y;
      m.sum_xx += std::int64_t{x} * x;
      m.sum_yy += std::int64_t{y} * y;
      m.sum_xy += std::int64_t{x} * y;
    }
  }
  return shape_from_moments(m);
}

AggregateOrientation aggregate_orientation(const BinaryImage& pattern, double stretch_angle_deg,
                                           const AggregateOptions& options) {
  const BinaryImage closed = close(pattern, line_element(options.line_length, stretch_angle_deg));
  const ComponentLabels labels = label_components(closed, Adjacency::kEight);
  AggregateOrientation out;
  std::vector<double> angles;
  for (std::size_t k = 0; k < labels.sizes.size(); ++k) {
    if (labels.sizes[k] <= options.min_area) continue;
    const CellShape shape =
        image_shape(component_mask(closed, labels, static_cast<std::int32_t>(k)));
    out.aggregates.push_back({labels.sizes[k], shape});
    angles.push_back(shape.orientation_deg);
  }
  out.mean_orientation_deg = mean_orientation_deg(angles);
  return out;
}

}  // namespace cellmatrix::morphometry
