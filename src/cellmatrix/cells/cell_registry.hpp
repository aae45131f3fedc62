// Cells and their kinds, with geometry kept incrementally as sites are gained and lost.
//
// Per cell: kind τ(σ), target area A(σ), area a(σ), perimeter (number of ordered pairs
// (site of σ, neighbour not of σ) in the perimeter stencil), and the first and second
// moments Σx, Σy, Σx², Σy², Σxy of its site coordinates, from which the centroid (thesis
// eq. 2.11) and the inertia tensor (eq. 2.14) follow. Moments are exact 64-bit integers,
// so the incremental values equal a recount bit for bit. On a periodic axis a site enters
// the sums as the image nearest to the cell's current centroid, so that cells crossing the
// boundary keep a continuous (unwrapped) centroid; this assumes a cell spans less than half
// the lattice along a periodic axis.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "cellmatrix/core/ids.hpp"

namespace cellmatrix {

class CheckpointWriter;
class CheckpointReader;

struct CellKind {
  std::string name;
  double target_area = 0.0;  // sites; the default A(σ) of new cells of this kind
};

struct CellMoments {
  std::int64_t area = 0;
  std::int64_t perimeter = 0;
  std::int64_t sum_x = 0;
  std::int64_t sum_y = 0;
  std::int64_t sum_xx = 0;
  std::int64_t sum_yy = 0;
  std::int64_t sum_xy = 0;
  friend bool operator==(const CellMoments&, const CellMoments&) = default;
};

// Shape measures of thesis §2.4.4 from the inertia tensor of a cell.
struct CellShape {
  double centroid_x = 0.0;  // site coordinates (x of site (x, y)), unwrapped
  double centroid_y = 0.0;
  double length = 0.0;             // l = 4·sqrt(e₂/a), e₂ the largest eigenvalue of I
  double eccentricity = 0.0;       // sqrt(1 − (e₁/e₂)²), thesis Methods §2.4.4
  double eccentricity_axes = 0.0;  // sqrt(1 − e₁/e₂) = sqrt(1 − b²/a²), figure captions
  double orientation_deg = 0.0;    // long axis, counter-clockwise from +x, in [0, 180)
};

class CellRegistry {
 public:
  // kinds[0] must be the medium. period_x/period_y: lattice extent along a periodic axis,
  // 0 for a walled axis.
  CellRegistry(std::vector<CellKind> kinds, int period_x, int period_y);

  const std::vector<CellKind>& kinds() const { return kinds_; }
  KindId kind_count() const { return static_cast<KindId>(kinds_.size()); }
  KindId find_kind(const std::string& name) const;  // kind_count() if absent

  // Creates an empty cell of `kind`; returns its id (ids are dense: 1, 2, ...).
  CellId add_cell(KindId kind);
  CellId cell_count() const { return static_cast<CellId>(kind_.size()); }  // incl. medium

  KindId kind(CellId c) const { return kind_[c]; }
  const KindId* kind_table() const { return kind_.data(); }
  double target_area(CellId c) const { return target_area_[c]; }
  void set_target_area(CellId c, double area) { target_area_[c] = area; }
  std::int64_t area(CellId c) const { return moments_[c].area; }
  const CellMoments& moments(CellId c) const { return moments_[c]; }

  void add_site(CellId c, int x, int y);
  void remove_site(CellId c, int x, int y);
  void add_perimeter(CellId c, std::int64_t delta) { moments_[c].perimeter += delta; }
  void reset_moments();

  CellShape shape(CellId c) const;

  // Checkpoints: per cell kind, target area and the (unwrapped) moments, which a recount
  // could not reproduce on a periodic lattice. load_state() requires the same kinds.
  void save_state(CheckpointWriter& out) const;
  void load_state(CheckpointReader& in);

 private:
  int unwrapped(int coordinate, std::int64_t sum, std::int64_t area, int period) const;

  std::vector<CellKind> kinds_;
  int period_x_;
  int period_y_;
  std::vector<KindId> kind_;
  std::vector<double> target_area_;
  std::vector<CellMoments> moments_;
};

// Shape from moments alone (used by CellRegistry::shape and by analysis of saved lattices).
CellShape shape_from_moments(const CellMoments& m);

}  // namespace cellmatrix
