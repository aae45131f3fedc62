#include "cellmatrix/cells/cell_registry.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "cellmatrix/core/checkpoint_archive.hpp"

namespace cellmatrix {

CellRegistry::CellRegistry(std::vector<CellKind> kinds, int period_x, int period_y)
    : kinds_(std::move(kinds)), period_x_(period_x), period_y_(period_y) {
  if (kinds_.empty()) throw std::invalid_argument("at least the medium kind is required");
  kind_.push_back(kMediumKind);
  target_area_.push_back(0.0);
  moments_.emplace_back();
}

KindId CellRegistry::find_kind(const std::string& name) const {
  for (KindId k = 0; k < kind_count(); ++k) {
    if (kinds_[k].name == name) return k;
  }
  return kind_count();
}

CellId CellRegistry::add_cell(KindId kind) {
  if (kind == kMediumKind || kind >= kind_count()) {
    throw std::invalid_argument("a cell needs a non-medium kind");
  }
  kind_.push_back(kind);
  target_area_.push_back(kinds_[kind].target_area);
  moments_.emplace_back();
  return static_cast<CellId>(kind_.size() - 1);
}

// The image of `coordinate` (mod period) nearest to the current mean sum/area.
int CellRegistry::unwrapped(int coordinate, std::int64_t sum, std::int64_t area, int period) const {
  if (period == 0 || area == 0) return coordinate;
  const double mean = static_cast<double>(sum) / static_cast<double>(area);
  const double shift = std::round((mean - coordinate) / period);
  return coordinate + static_cast<int>(shift) * period;
}

void CellRegistry::add_site(CellId c, int x, int y) {
  CellMoments& m = moments_[c];
  // The medium is not compact: its moments are plain sums, never unwrapped.
  const bool wrap = c != kMediumCell;
  const std::int64_t ux = wrap ? unwrapped(x, m.sum_x, m.area, period_x_) : x;
  const std::int64_t uy = wrap ? unwrapped(y, m.sum_y, m.area, period_y_) : y;
  m.area += 1;
  m.sum_x += ux;
  m.sum_y += uy;
  m.sum_xx += ux * ux;
  m.sum_yy += uy * uy;
  m.sum_xy += ux * uy;
}

void CellRegistry::remove_site(CellId c, int x, int y) {
  CellMoments& m = moments_[c];
  const bool wrap = c != kMediumCell;
  const std::int64_t ux = wrap ? unwrapped(x, m.sum_x, m.area, period_x_) : x;
  const std::int64_t uy = wrap ? unwrapped(y, m.sum_y, m.area, period_y_) : y;
  m.area -= 1;
  m.sum_x -= ux;
  m.sum_y -= uy;
  m.sum_xx -= ux * ux;
  m.sum_yy -= uy * uy;
  m.sum_xy -= ux * uy;
}

void CellRegistry::reset_moments() {
  for (CellMoments& m : moments_) m = CellMoments{};
}

void CellRegistry::save_state(CheckpointWriter& out) const {
  out.write(static_cast<std::uint32_t>(kinds_.size()));
  for (const CellKind& k : kinds_) {
    out.write_string(k.name);
    out.write(k.target_area);
  }
  out.write(std::int32_t{period_x_});
  out.write(std::int32_t{period_y_});
  out.write_array(kind_);
  out.write_array(target_area_);
  out.write_array(moments_);
}

void CellRegistry::load_state(CheckpointReader& in) {
  const auto kinds = in.read<std::uint32_t>();
  if (kinds != kinds_.size()) {
    in.fail(std::to_string(kinds) + " cell kinds, this simulation has " +
            std::to_string(kinds_.size()));
  }
  for (const CellKind& k : kinds_) {
    const std::string name = in.read_string();
    const auto target_area = in.read<double>();
    if (name != k.name || target_area != k.target_area) {
      in.fail("cell kind '" + name + "' (target area " + std::to_string(target_area) +
              ") where this simulation has '" + k.name + "' (target area " +
              std::to_string(k.target_area) + ")");
    }
  }
  const auto period_x = in.read<std::int32_t>();
  const auto period_y = in.read<std::int32_t>();
  if (period_x != period_x_ || period_y != period_y_) in.fail("other periodic axes");
  in.read_array(kind_);
  in.read_array(target_area_);
  in.read_array(moments_);
  if (kind_.size() != target_area_.size() || kind_.size() != moments_.size() || kind_.empty()) {
    in.fail("inconsistent cell tables");
  }
}

CellShape CellRegistry::shape(CellId c) const {
  return shape_from_moments(moments_[c]);
}

CellShape shape_from_moments(const CellMoments& m) {
  CellShape s;
  if (m.area == 0) return s;
  const double a = static_cast<double>(m.area);
  s.centroid_x = static_cast<double>(m.sum_x) / a;
  s.centroid_y = static_cast<double>(m.sum_y) / a;
  // Central second moments (the covariance times a). The inertia tensor of eq. 2.14 has the
  // same eigenvalues; its eigenvector of the largest eigenvalue is the minor axis, so the long
  // axis is taken from the covariance (as the original code does), see model-spec §0.
  const double cxx = static_cast<double>(m.sum_xx) - a * s.centroid_x * s.centroid_x;
  const double cyy = static_cast<double>(m.sum_yy) - a * s.centroid_y * s.centroid_y;
  const double cxy = static_cast<double>(m.sum_xy) - a * s.centroid_x * s.centroid_y;
  const double half_trace = 0.5 * (cxx + cyy);
  const double radius = std::sqrt(0.25 * (cxx - cyy) * (cxx - cyy) + cxy * cxy);
  const double e2 = std::max(0.0, half_trace + radius);
  const double e1 = std::max(0.0, half_trace - radius);
  s.length = 4.0 * std::sqrt(e2 / a);
  if (e2 > 0.0) {
    const double ratio = e1 / e2;
    s.eccentricity = std::sqrt(std::max(0.0, 1.0 - ratio * ratio));
    s.eccentricity_axes = std::sqrt(std::max(0.0, 1.0 - ratio));
  }
  double angle = 0.5 * std::atan2(2.0 * cxy, cxx - cyy) * 180.0 / std::numbers::pi;
  if (angle < 0.0) angle += 180.0;
  if (angle >= 180.0) angle -= 180.0;
  s.orientation_deg = angle;
  return s;
}

}  // namespace cellmatrix
