#include "cellmatrix/cpm/cpm_state.hpp"

#include <stdexcept>
#include <string>

#include "cellmatrix/core/checkpoint_archive.hpp"

namespace cellmatrix {
namespace {

int period(const Lattice& lattice, bool along_x) {
  if (along_x) return lattice.boundary_x() == Boundary::kPeriodic ? lattice.width() : 0;
  return lattice.boundary_y() == Boundary::kPeriodic ? lattice.height() : 0;
}

}  // namespace

CpmState::CpmState(Lattice lattice, CellRegistry cells, const Neighbourhood& perimeter_stencil)
    : lattice_(std::move(lattice)),
      cells_(std::move(cells)),
      perimeter_offsets_(lattice_.padded_offsets(perimeter_stencil)) {
  // A stencil that wraps onto itself would make a site its own neighbour.
  const int needed = 2 * perimeter_stencil.reach() + 1;
  if ((period(lattice_, true) != 0 && lattice_.width() < needed) ||
      (period(lattice_, false) != 0 && lattice_.height() < needed)) {
    throw std::invalid_argument("a periodic axis must be at least " + std::to_string(needed) +
                                " sites long for the " + perimeter_stencil.description() +
                                " neighbourhood");
  }
  recount();  // the lattice may arrive with cells in it (and is all medium at least)
}

void CpmState::copy_site(SiteIndex target, CellId new_cell) {
  const CellId old_cell = lattice_.at(target);
  if (old_cell == new_cell) return;
  // Each neighbour n: the pair (target, n) stops being unlike for old_cell unless n is
  // old_cell, and starts being unlike for new_cell unless n is new_cell; n's own perimeter
  // changes by the difference.
  std::int64_t old_change = 0;
  std::int64_t new_change = 0;
  const CellId* around = lattice_.data() + target;
  for (SiteIndex offset : perimeter_offsets_) {
    const CellId neighbour = around[offset];
    if (neighbour == kOutsideLattice) continue;
    const int was_unlike = neighbour != old_cell;
    const int is_unlike = neighbour != new_cell;
    old_change -= was_unlike;
    new_change += is_unlike;
    if (is_unlike != was_unlike) cells_.add_perimeter(neighbour, is_unlike - was_unlike);
  }
  cells_.add_perimeter(old_cell, old_change);
  cells_.add_perimeter(new_cell, new_change);
  const int x = lattice_.x_of(target);
  const int y = lattice_.y_of(target);
  cells_.remove_site(old_cell, x, y);
  cells_.add_site(new_cell, x, y);
  lattice_.set(target, new_cell);
  ++version_;
}

void CpmState::recount() {
  cells_.reset_moments();
  for (int y = 0; y < lattice_.height(); ++y) {
    for (int x = 0; x < lattice_.width(); ++x) {
      const SiteIndex i = lattice_.index(x, y);
      const CellId c = lattice_.at(i);
      cells_.add_site(c, x, y);
      for (SiteIndex offset : perimeter_offsets_) {
        const CellId neighbour = lattice_.at(i + offset);
        if (neighbour != kOutsideLattice && neighbour != c) cells_.add_perimeter(c, 1);
      }
    }
  }
  ++version_;
}

void CpmState::save_state(CheckpointWriter& out) const {
  lattice_.save_state(out);
  cells_.save_state(out);
  out.write(version_);
}

void CpmState::load_state(CheckpointReader& in) {
  lattice_.load_state(in);
  cells_.load_state(in);
  version_ = in.read<std::uint64_t>();
}

std::vector<CellMoments> count_moments(const Lattice& lattice, const CellRegistry& cells,
                                       const Neighbourhood& perimeter_stencil) {
  CpmState copy(lattice, cells, perimeter_stencil);
  copy.recount();
  std::vector<CellMoments> out;
  for (CellId c = 0; c < copy.cells().cell_count(); ++c) out.push_back(copy.cells().moments(c));
  return out;
}

}  // namespace cellmatrix
