// The CPM lattice: nx × ny sites holding cell ids σ(x), with fixed walls or periodic
// boundaries per axis.
//
// Storage is padded by a halo of `halo` sites on every side so that a stencil lookup is
// always `index + offset`, without a bounds test in the hot loop. Beyond a wall the halo
// holds kOutsideLattice; on a periodic axis it holds live copies of the sites on the other
// side (kept in sync by set()). A SiteIndex is an index into this padded storage.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "cellmatrix/core/ids.hpp"
#include "cellmatrix/lattice/neighbourhood.hpp"

namespace cellmatrix {

class CheckpointWriter;
class CheckpointReader;

enum class Boundary { kWall, kPeriodic };

// Lengths are given in µm (the lattice spacing, the thesis's tables); the substrate, the
// traction and the reaction–diffusion solve work in SI metres.
inline constexpr double kMetresPerMicrometre = 1e-6;
inline constexpr double kMicrometresPerMetre = 1e6;

class Lattice {
 public:
  Lattice(int width, int height, Boundary boundary_x, Boundary boundary_y, int halo);

  int width() const { return width_; }
  int height() const { return height_; }
  int halo() const { return halo_; }
  Boundary boundary_x() const { return boundary_x_; }
  Boundary boundary_y() const { return boundary_y_; }
  std::int64_t site_count() const { return static_cast<std::int64_t>(width_) * height_; }

  // The side of a site, Δx (1 µm unless set): the one place µm becomes m.
  double spacing_um() const { return spacing_um_; }
  double spacing_m() const { return spacing_um_ * kMetresPerMicrometre; }
  void set_spacing_um(double spacing_um);

  SiteIndex index(int x, int y) const { return (y + halo_) * stride_ + (x + halo_); }
  // Site of the n-th real site in row-major order (n < site_count()).
  SiteIndex index_of_nth(std::int64_t n) const {
    return index(static_cast<int>(n % width_), static_cast<int>(n / width_));
  }
  int x_of(SiteIndex i) const { return i % stride_ - halo_; }
  int y_of(SiteIndex i) const { return i / stride_ - halo_; }
  // The real site a halo index aliases (itself for a real site), or -1 beyond a wall.
  SiteIndex real_site(SiteIndex i) const { return real_site_[i]; }
  bool is_real(SiteIndex i) const { return real_site_[i] == i; }

  CellId at(SiteIndex i) const { return cells_[i]; }
  CellId at(int x, int y) const { return cells_[index(x, y)]; }
  const CellId* data() const { return cells_.data(); }
  std::size_t padded_size() const { return cells_.size(); }
  // Assigns a real site and its periodic halo images.
  void set(SiteIndex i, CellId cell);

  // Padded-index offsets of a stencil; requires stencil.reach() <= halo().
  std::vector<SiteIndex> padded_offsets(const Neighbourhood& stencil) const;
  SiteIndex padded_offset(Offset o) const { return o.dy * stride_ + o.dx; }

  // Row-major copy of the real sites (x + y·width), for output and tests.
  std::vector<CellId> snapshot() const;

  // Checkpoints: the cell id of every padded site (halo images included). load_state()
  // requires a lattice of the same extents, halo and boundaries.
  void save_state(CheckpointWriter& out) const;
  void load_state(CheckpointReader& in);

 private:
  void build_real_site_map();

  int width_;
  int height_;
  Boundary boundary_x_;
  Boundary boundary_y_;
  int halo_;
  int stride_;
  double spacing_um_ = 1.0;
  std::vector<CellId> cells_;
  std::vector<SiteIndex> real_site_;
  // Periodic images in the halo, as compressed rows: the images of real site i are
  // image_sites_[image_begin_[i] .. image_begin_[i + 1]) (empty without periodic axes).
  std::vector<SiteIndex> image_begin_;
  std::vector<SiteIndex> image_sites_;
  bool has_periodic_axis_ = false;
};

}  // namespace cellmatrix
