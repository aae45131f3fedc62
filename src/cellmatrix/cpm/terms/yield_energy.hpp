// The focal-adhesion yield energy (thesis eq. 4.1, 4.3, 4.12, 4.13; §4.4.1, §4.4.4; model-spec
// §0 and §5).
//
// Y is the energy a copy must overcome on top of ΔH: the sampler accepts with probability
// min(1, exp(−(ΔH + Y)/T)) (eq. 4.1 with the sign of the exponent corrected). Y is not part of
// H (it is dissipated when the actin–integrin link breaks, not stored), so it never enters an
// energy ledger.
//
// For a copy of σ(x) into x′, with N = N(x′) the focal-adhesion cluster size at the target and
// g = max(0, g(x′)) the positive hydrostatic stress (σ_xx + σ_yy)/2 of the substrate under it
// (eq. 4.12):
//
//   Y = λ_N·(N − N₀)/D·(1 + p·g/(σ_h + g))    retraction (x′ a cell, x medium) and N > N₀
//     = 0                                      otherwise
//
//   D = N_h − N₀ + N − N₀ = N_h − 2N₀ + N      denominator = "original" (default; the FA code)
//   D = N_h + N                                denominator = "thesis"   (eq. 4.3/4.13 as printed)
//
// With the original denominator Y is a saturating function of the excess n = N − N₀,
// λ_N·n/((N_h − N₀) + n), which is λ_N/2 at N = N_h; the printed one reaches only
// λ_N·(N_h − N₀)/(2N_h) there. p = 0 is model M1 (no stress reinforcement), p = 1 model M2
// (matrix-stress induced adhesion strengthening, eq. 4.13).
//
// Which copies: model-spec §0 reads eq. 4.13's indicator 1_{s(x)=1}·1_{s(x)=0} as "the target
// x′ holds the cell and the source x is medium" — a retraction of a cell site into the matrix,
// which breaks the adhesions of x′. Extensions (target medium) cost no yield: the new site has
// no adhesion yet (it gets N₀ after the copy). Cell–cell copies (target a cell, source another
// cell) also cost none: the thesis has a single cell and its indicator requires the source to
// be matrix; the replaced site stays on the substrate, covered by a cell. This follows the
// model-spec rule literally; a cell–cell variant would be a new option.
//
// Units. N, N₀ and N_h share one unit, and Y depends only on their ratios, so any integrin unit
// gives the same Y. Defaults are the original's (integrins in units of 100): N₀ = 50,
// N_h = 200. The thesis (table 4.1, unscaled integrins) has N₀ = 5000 and, correspondingly,
// N_h = 20000 (the table does not list N_h). λ_N = 4 (energy, table 4.1), σ_h = 5000 Pa
// (N/m², table 4.1), p = 1 in table 4.1 (M2); M1 runs use p = 0.
//
// Fields (read live at every evaluation, at the target x′, which is always a real site):
//   adhesion_field  SiteField<double> of N per site (default "adhesion_size"), written by the
//                   focal-adhesion dynamics
//   stress_field    SiteField<double> of the hydrostatic stress in Pa (default
//                   "hydrostatic_stress", which the substrate writes already clipped at 0);
//                   negative values are clipped here as well. Needed only when p > 0: with
//                   p = 0 it is not looked up (M1 needs no substrate stress).
//
//   [yield]
//   type = "focal_adhesion"
//   lambda = 4
//   reinforcement = 1          # M2; 0 = M1
//   denominator = "original"   # or "thesis"
//
// Cost per call: two compares for a copy that is no retraction into medium; otherwise one field
// read, one compare and (N > N₀) one division, plus one field read and division with p > 0.
#pragma once

#include <string_view>

#include "cellmatrix/cpm/energy_term.hpp"
#include "cellmatrix/cpm/terms/register_yield.hpp"
#include "cellmatrix/lattice/site_field.hpp"

namespace cellmatrix {

enum class YieldDenominator {
  kOriginal,  // N_h − 2N₀ + N (the FA code; default)
  kThesis     // N_h + N (eq. 4.3/4.13 as printed)
};

struct FocalAdhesionYieldParams {
  double lambda = 4.0;          // λ_N, energy
  double nascent_size = 50.0;   // N₀, integrins (units of 100)
  double half_size = 200.0;     // N_h, integrins (units of 100)
  double stress_half = 5000.0;  // σ_h, Pa
  double reinforcement = 1.0;   // p: 0 = M1, 1 = M2
  YieldDenominator denominator = YieldDenominator::kOriginal;
};

class FocalAdhesionYield final : public YieldEnergy {
 public:
  // adhesion (N per site) and stress (hydrostatic stress per site, Pa) must outlive the yield;
  // stress may be null only when p = 0. Throws std::invalid_argument for λ_N < 0, N₀ < 0,
  // σ_h ≤ 0, p < 0, N_h < N₀ with the original denominator (D could vanish) or N_h < 0, and
  // for fields of different sizes.
  FocalAdhesionYield(FocalAdhesionYieldParams params, const SiteField<double>& adhesion,
                     const SiteField<double>* stress = nullptr);
  std::string_view name() const override { return "focal_adhesion"; }
  double yield_energy(const CopyAttempt& attempt, const CpmState& state) const override;

  // Y of a retraction of a site with cluster size N and hydrostatic stress (Pa; negative
  // values count as 0, eq. 4.12): 0 for N ≤ N₀. Exposed for tests and plots.
  double yield_of(double adhesion_size, double hydrostatic_stress) const;
  const FocalAdhesionYieldParams& params() const { return params_; }

 private:
  FocalAdhesionYieldParams params_;
  const SiteField<double>& adhesion_;
  const SiteField<double>* stress_;
  double denominator_offset_;  // D − N: N_h − 2N₀ (original) or N_h (thesis)
};

// The registry entry of type "focal_adhesion": parameters lambda, nascent_size, half_size,
// stress_half, reinforcement, denominator, adhesion_field, stress_field (defaults above). A
// missing or mistyped field, or one that does not match the lattice, is an InputError naming
// its key; so are N_h < N₀ with the original denominator.
YieldFactory focal_adhesion_yield_factory();

}  // namespace cellmatrix
