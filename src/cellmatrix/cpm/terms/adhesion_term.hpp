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
// medium) for every extension and retraction of the single ch. 4 cell). With include_centre =
// true, delta_energy() adds exactly that (the centre is one more stencil offset, 0, which
// total_energy() skips as a like pair), so H itself is unchanged but ΔH ≠ H(after) −
// H(before) by J(τ_s, τ_t): that configuration is excluded from the generic ΔH invariant and
// checked as ΔH(plain) + J(τ_s, τ_t) instead (energy_term_test.cpp). As with the directional
// durotaxis term, the sampler's energy ledger then exceeds H(end) − H(start) by Σ J(τ_s, τ_t)
// over the accepted copies. Default false.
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
#include <vector>

#include "cellmatrix/cpm/energy_term.hpp"

namespace cellmatrix {

struct AdhesionParams {
  std::vector<double> contact_energy;  // J, kind_count × kind_count, symmetric
  Neighbourhood neighbourhood = Neighbourhood::of_order(2);
  bool include_centre = false;  // ΔH also counts the target site (the ch. 4 original, above)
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
