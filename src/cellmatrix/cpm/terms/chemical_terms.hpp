// CPM terms that read a chemical field c (a SiteField<double> written by a reaction–diffusion
// phase). Both are directional — they depend on which site is the source — and have no H:
// copy biases (energy_term.hpp), like durotaxis.
//
// chemoinhibition (thesis eq. 6.2/6.11): an extension of a cell into the medium costs
//   ΔH = +χ·c(x′)
// (x′ the target); with `cell_cell = true` extensions into another cell are inhibited too
// (§6.3.3). χ: energy per concentration unit (ch. 6: 250).
//
// chemotaxis (Merks et al. 2008, the model ch. 6 compares with): an extension of a cell gains
//   ΔH = −λ_c·(c(x′) − c(x))
// (x the source); with `contact_inhibited = true` only extensions into the medium count.
//
//   [energy.inhibition]
//   type = "chemoinhibition"
//   field = "inhibitor"
//   chi = 250
#pragma once

#include <string_view>

#include "cellmatrix/cpm/energy_term.hpp"
#include "cellmatrix/cpm/terms/register_terms.hpp"
#include "cellmatrix/lattice/site_field.hpp"

namespace cellmatrix {

class ChemoinhibitionBias final : public CopyBias {
 public:
  ChemoinhibitionBias(double chi, bool cell_cell, const SiteField<double>& field)
      : chi_(chi), cell_cell_(cell_cell), field_(field) {}
  std::string_view name() const override { return "chemoinhibition"; }
  double bias(const CopyAttempt& a, const CpmState&) const override {
    if (!a.is_extension()) return 0.0;
    if (a.target_cell != kMediumCell && !cell_cell_) return 0.0;
    return chi_ * field_[a.target];
  }

 private:
  double chi_;
  bool cell_cell_;
  const SiteField<double>& field_;
};

class ChemotaxisBias final : public CopyBias {
 public:
  ChemotaxisBias(double lambda, bool contact_inhibited, const SiteField<double>& field)
      : lambda_(lambda), contact_inhibited_(contact_inhibited), field_(field) {}
  std::string_view name() const override { return "chemotaxis"; }
  double bias(const CopyAttempt& a, const CpmState& state) const override {
    if (!a.is_extension()) return 0.0;
    if (contact_inhibited_ && a.target_cell != kMediumCell) return 0.0;
    const SiteIndex source = state.lattice().real_site(a.source);
    return -lambda_ * (field_[a.target] - field_[source]);
  }

 private:
  double lambda_;
  bool contact_inhibited_;
  const SiteField<double>& field_;
};

EnergyTermFactory chemoinhibition_term_factory();
EnergyTermFactory chemotaxis_term_factory();

}  // namespace cellmatrix
