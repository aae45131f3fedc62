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
// used directly, e.g. ch. 2 J(cell, medium) = 1.25, J(cell, cell) = 2.5); the neighbourhood;
// include_centre. Sites beyond a wall are no neighbours.
//
// include_centre (the ch. 4 quirk, model-spec §2; only with neighbourhood = "disc"): the
// original FA code's "neighbourhood order 10" is the disc r² ≤ 100 (316 neighbours) and its ΔH
// loop also visits the target site x′ itself, with its old value σ_t on both sides. That adds
//
//   J(τ_s, τ_t)·(1 − δ(s, t)) − J(τ_t, τ_t)·(1 − δ(t, t)) = J(τ_s, τ_t)
//
// to every evaluated copy (σ_s ≠ σ_t always): a constant cost per copy type (e.g. J(cell,
// medium) for every extension and retraction of the single ch. 4 cell). It is no difference
// of H, so include_centre = true adds it as a copy bias (AdhesionCentreBias, right after the
// adhesion term: the acceptance sums ΔH_adhesion + J(τ_s, τ_t) first, as the original's loop
// did), and the energy ledger keeps ΔH exact with Σ J(τ_s, τ_t) over the accepted copies in
// the bias work. Default false.
//
//   [energy.adhesion]
//   order = 2
//   J = { "cell:medium" = 1.25, "cell:cell" = 2.5 }
//
//   [energy.adhesion]          # ch. 4 as in the original FA code
//   neighbourhood = "disc"
//   radius = 10
//   include_centre = true
//   J = { "cell:medium" = 3000 }
#pragma once

#include <string_view>
#include <utility>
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

// include_centre: the original's visit of the target site x′ in the ΔH loop, which adds
// J(τ_s, τ_t)·(1 − δ(s, t)) − J(τ_t, τ_t)·(1 − δ(t, t)) = J(τ_s, τ_t) to every copy.
class AdhesionCentreBias final : public CopyBias {
 public:
  AdhesionCentreBias(std::vector<double> contact_energy, KindId kind_count)
      : contact_energy_(std::move(contact_energy)), kind_count_(kind_count) {}
  std::string_view name() const override { return "adhesion_centre"; }
  double bias(const CopyAttempt& attempt, const CpmState& state) const override {
    const KindId* kind_of = state.cells().kind_table();
    return contact_energy_[kind_of[attempt.source_cell] * kind_count_ +
                           kind_of[attempt.target_cell]];
  }

 private:
  std::vector<double> contact_energy_;
  KindId kind_count_;
};

}  // namespace cellmatrix
