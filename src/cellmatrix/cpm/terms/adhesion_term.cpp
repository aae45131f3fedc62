#include "cellmatrix/cpm/terms/adhesion_term.hpp"

#include <stdexcept>
#include <utility>

#include "cellmatrix/core/branch_free.hpp"

namespace cellmatrix {

AdhesionTerm::AdhesionTerm(AdhesionParams params, const Lattice& lattice, KindId kind_count)
    : contact_energy_(std::move(params.contact_energy)),
      kind_count_(kind_count),
      offsets_(lattice.padded_offsets(params.neighbourhood)) {
  if (contact_energy_.size() != static_cast<std::size_t>(kind_count) * kind_count) {
    throw std::invalid_argument("adhesion: J must be kind_count × kind_count");
  }
}

double AdhesionTerm::delta_energy(const CopyAttempt& attempt, const CpmState& state) const {
  const Lattice& lattice = state.lattice();
  const KindId* kind_of = state.cells().kind_table();
  const CellId gaining = attempt.source_cell;
  const CellId losing = attempt.target_cell;
  const double* gaining_row = &contact_energy_[kind_of[gaining] * kind_count_];
  const double* losing_row = &contact_energy_[kind_of[losing] * kind_count_];
  const CellId* around = lattice.data() + attempt.target;
  double delta = 0.0;
  for (SiteIndex offset : offsets_) {
    const CellId neighbour = around[offset];
    if (neighbour == kOutsideLattice) continue;  // rare: only next to a wall
    const KindId neighbour_kind = kind_of[neighbour];
    // Branch-free: whether a neighbour belongs to either cell is unpredictable.
    delta += masked_unless(gaining_row[neighbour_kind], neighbour != gaining) -
             masked_unless(losing_row[neighbour_kind], neighbour != losing);
  }
  return delta;
}

double AdhesionTerm::total_energy(const CpmState& state) const {
  const Lattice& lattice = state.lattice();
  const KindId* kind_of = state.cells().kind_table();
  double twice_total = 0.0;  // every unordered pair is seen from both of its sites
  for (int y = 0; y < lattice.height(); ++y) {
    for (int x = 0; x < lattice.width(); ++x) {
      const SiteIndex site = lattice.index(x, y);
      const CellId own = lattice.at(site);
      for (SiteIndex offset : offsets_) {
        const CellId neighbour = lattice.at(site + offset);
        if (neighbour == kOutsideLattice || neighbour == own) continue;
        twice_total += contact(kind_of[own], kind_of[neighbour]);
      }
    }
  }
  return 0.5 * twice_total;
}

}  // namespace cellmatrix
