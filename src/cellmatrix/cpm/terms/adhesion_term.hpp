// Adhesion (thesis eq. 1.1, 2.1, 3.1, 6.7; line tension of eq. 4.2).
//
//   H_adhesion = Σ_{(x, x′)} J(τ(σ(x)), τ(σ(x′)))·(1 − δ(σ(x), σ(x′)))
//
// over unordered pairs of sites within the adhesion neighbourhood (order 1..10, or a disc of
// radius r). For a copy of σ_s into x′ (which held σ_t):
//
//   ΔH = Σ_{n ∈ N(x′)} [ J(τ_s, τ_n)(1 − δ(s, n)) − J(τ_t, τ_n)(1 − δ(t, n)) ].
//
// Parameters: J per unordered pair of kinds (energy per neighbour pair; the thesis values are
// used directly, e.g. ch. 2 J(cell, medium) = 1.25, J(cell, cell) = 2.5); the neighbourhood.
// Sites beyond a wall are no neighbours.
//
//   [energy.adhesion]
//   neighbourhood_order = 2
//   J = { "cell:medium" = 1.25, "cell:cell" = 2.5 }
#pragma once

#include <string_view>
#include <vector>

#include "cellmatrix/cpm/energy_term.hpp"

namespace cellmatrix {

struct AdhesionParams {
  std::vector<double> contact_energy;  // J, kind_count × kind_count, symmetric
  Neighbourhood neighbourhood = Neighbourhood::of_order(2);
};

class AdhesionTerm final : public EnergyTerm {
 public:
  AdhesionTerm(AdhesionParams params, const Lattice& lattice, KindId kind_count);
  std::string_view name() const override { return "adhesion"; }
  double delta_energy(const CopyAttempt& attempt, const CpmState& state) const override;
  double total_energy(const CpmState& state) const override;

 private:
  double contact(KindId a, KindId b) const { return contact_energy_[a * kind_count_ + b]; }

  std::vector<double> contact_energy_;
  KindId kind_count_;
  std::vector<SiteIndex> offsets_;
};

}  // namespace cellmatrix
