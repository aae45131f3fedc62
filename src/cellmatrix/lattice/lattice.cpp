#include "cellmatrix/lattice/lattice.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "cellmatrix/core/checkpoint_archive.hpp"

namespace cellmatrix {
namespace {

// Wraps a padded coordinate onto [0, n) for a periodic axis; -1 if it lies beyond a wall.
int real_coordinate(int c, int n, Boundary boundary) {
  if (c >= 0 && c < n) return c;
  if (boundary == Boundary::kWall) return -1;
  return ((c % n) + n) % n;
}

}  // namespace

Lattice::Lattice(int width, int height, Boundary boundary_x, Boundary boundary_y, int halo)
    : width_(width),
      height_(height),
      boundary_x_(boundary_x),
      boundary_y_(boundary_y),
      halo_(halo),
      stride_(width + 2 * halo) {
  if (width < 1 || height < 1) throw std::invalid_argument("lattice extents must be >= 1");
  if (halo < 1) throw std::invalid_argument("lattice halo must be >= 1");
  const std::int64_t padded = static_cast<std::int64_t>(stride_) * (height + 2 * halo);
  if (padded > 0x7FFFFFFF) throw std::invalid_argument("lattice too large for 32-bit indices");
  cells_.assign(static_cast<std::size_t>(padded), kOutsideLattice);
  build_real_site_map();
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) set(index(x, y), kMediumCell);
  }
}

void Lattice::build_real_site_map() {
  real_site_.assign(cells_.size(), -1);
  has_periodic_axis_ = boundary_x_ == Boundary::kPeriodic || boundary_y_ == Boundary::kPeriodic;
  const int padded_height = height_ + 2 * halo_;
  std::vector<SiteIndex> image_count(has_periodic_axis_ ? cells_.size() : 0, 0);
  for (int py = 0; py < padded_height; ++py) {
    for (int px = 0; px < stride_; ++px) {
      const int x = real_coordinate(px - halo_, width_, boundary_x_);
      const int y = real_coordinate(py - halo_, height_, boundary_y_);
      const SiteIndex padded = py * stride_ + px;
      if (x < 0 || y < 0) continue;
      const SiteIndex real = index(x, y);
      real_site_[padded] = real;
      if (padded != real) ++image_count[real];
    }
  }
  if (!has_periodic_axis_) return;
  image_begin_.assign(cells_.size() + 1, 0);
  for (std::size_t i = 0; i < cells_.size(); ++i)
    image_begin_[i + 1] = image_begin_[i] + image_count[i];
  image_sites_.assign(static_cast<std::size_t>(image_begin_.back()), 0);
  std::vector<SiteIndex> fill(image_begin_.begin(), image_begin_.end() - 1);
  for (std::size_t padded = 0; padded < cells_.size(); ++padded) {
    const SiteIndex real = real_site_[padded];
    if (real >= 0 && real != static_cast<SiteIndex>(padded)) {
      image_sites_[fill[real]++] = static_cast<SiteIndex>(padded);
    }
  }
}

void Lattice::set_spacing_um(double spacing_um) {
  if (!(spacing_um > 0.0) || !std::isfinite(spacing_um)) {
    throw std::invalid_argument("Lattice: the spacing must be positive and finite");
  }
  spacing_um_ = spacing_um;
}

void Lattice::set(SiteIndex i, CellId cell) {
  cells_[i] = cell;
  if (!has_periodic_axis_) return;
  for (SiteIndex k = image_begin_[i]; k < image_begin_[i + 1]; ++k) cells_[image_sites_[k]] = cell;
}

std::vector<SiteIndex> Lattice::padded_offsets(const Neighbourhood& stencil) const {
  if (stencil.reach() > halo_) {
    throw std::logic_error("stencil reach " + std::to_string(stencil.reach()) +
                           " exceeds lattice halo " + std::to_string(halo_));
  }
  std::vector<SiteIndex> offsets;
  offsets.reserve(stencil.offsets().size());
  for (const Offset& o : stencil.offsets()) offsets.push_back(padded_offset(o));
  return offsets;
}

void Lattice::save_state(CheckpointWriter& out) const {
  out.write(std::int32_t{width_});
  out.write(std::int32_t{height_});
  out.write(std::int32_t{halo_});
  out.write(static_cast<std::int32_t>(boundary_x_));
  out.write(static_cast<std::int32_t>(boundary_y_));
  out.write_array(cells_);
}

void Lattice::load_state(CheckpointReader& in) {
  const auto width = in.read<std::int32_t>();
  const auto height = in.read<std::int32_t>();
  const auto halo = in.read<std::int32_t>();
  const auto boundary_x = in.read<std::int32_t>();
  const auto boundary_y = in.read<std::int32_t>();
  if (width != width_ || height != height_ || halo != halo_ ||
      boundary_x != static_cast<std::int32_t>(boundary_x_) ||
      boundary_y != static_cast<std::int32_t>(boundary_y_)) {
    in.fail("the lattice is " + std::to_string(width) + " x " + std::to_string(height) + " (halo " +
            std::to_string(halo) + ", boundaries " + std::to_string(boundary_x) + "/" +
            std::to_string(boundary_y) + "), this simulation's " + std::to_string(width_) + " x " +
            std::to_string(height_) + " (halo " + std::to_string(halo_) + ")");
  }
  in.read_array_into(std::span<CellId>(cells_));
}

std::vector<CellId> Lattice::snapshot() const {
  std::vector<CellId> out;
  out.reserve(static_cast<std::size_t>(site_count()));
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) out.push_back(at(x, y));
  }
  return out;
}

}  // namespace cellmatrix
