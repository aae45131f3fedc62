// Durotaxis / mechanotaxis: strain-biased extensions and retractions (thesis eq. 2.8, 2.9,
// 3.2; §2.4.3, §3.4.1, supplementary §3.5; h(E) variants of supplementary fig. 2.11).
//
// For a copy of σ(x) into x′ with unit copy direction v_m = (x − x′)/|x − x′|
// (attempt.dx, attempt.dy normalised; only its square enters):
//
//   D(y)  = h(E(ε₁(y)))·(v₁·v_m)² + h(E(ε₂(y)))·(v₂·v_m)²          (eq. 2.8 / 3.2)
//   ΔH    = −λ(τ(σ(x)))·D(y_ext)           extension  (σ(x) a cell, σ(x′) medium; g = +1)
//         = +k·λ(τ(σ(x′)))·D(y_ret)        retraction (σ(x) medium, σ(x′) a cell; g = −1)
//         = 0                              cell–cell copy, cell_cell = "cancel" (g = 0, ch. 3)
//         = the sum of both lines          cell–cell copy, cell_cell = "both"
//
// ε₁ ≥ ε₂ and v₁ = (cos, sin), v₂ = (−sin, cos) are the principal strains and directions of
// the substrate element under site y, read from a SiteField<Principal> that the substrate
// rewrites every MCS. Which site y (site_rule): "target" — y_ext = y_ret = x′ (ch. 3 and the
// published code); "target_extension_source_retraction" — y_ext = x′, y_ret = x (ch. 2 text,
// "the ECM adjacent to the pseudopod"). k is the retraction factor of the ch. 3 discussion
// (ΔH_ret = −k·ΔH_ext-form, k = 0.5 or 2 in figs. 3.13/3.14).
//
// Cell–cell copies: ch. 3 states g = 0 (the extending and the retracting cell balance); ch. 2
// says only "g = 1 for extensions, −1 for retractions", which at a cell–cell interface reads
// most literally as both at once. "both" applies each part with its own cell's λ and its own
// site: with site_rule "target", k = 1 and equal λ this is exactly 0 again, so the two options
// differ only for the ch. 2 site rule, k ≠ 1 or different λ per kind. Default "cancel".
// The ch. 2 original code adds both parts whenever the source resp. the target is a cell (its
// extension part at x′, its retraction part at x), so the ch. 2 multi-cell scenarios use "both".
//
// Perceived stiffness (eq. 2.9), E₀ the substrate's Young's modulus under the site:
//   stiffening = "stretch":                  E(ε) = E₀(1 + ε/ε_st) for ε > 0, E₀ otherwise
//   stiffening = "stretch_and_compression":  E(ε) = E₀(1 + |ε|/ε_st)  (suppl. §3.5, ch. 3)
//
// Response h(E) (fig. 2.11; λ is the thesis value used with it):
//   "sigmoid"       1/(1 + exp(−β(E − E_θ)))                 (A, main text; λ = 10 / 24)
//   "saturating"    (E/E_θ)/(1 + E/E_θ)                      (B; λ = 25)
//   "linear"        min(E/α, 1)                              (C; λ = 20). The printed form is
//                   {E/α for E ≤ E_max, … for E ≥ E_max} with E_max = α = 30 kPa, so it is
//                   min(E/α, 1) whatever the lost second value was meant to be.
//   "gaussian"      exp(−(E − E_p)²/(2γ²))                   (D; λ = 10)
//   "sqrt_sigmoid"  ½(1 + x/sqrt(1 + x²)), x = β(E − E_θ)    (the original code's alternative)
//
// Parameters (units as written in the scenario; kPa values are converted to Pa once):
//   lambda             λ_dur per cell kind, energy ≥ 0 (ch. 2: 10; ch. 3: 24; ch. 3
//                      orientation analysis: 20)
//   strain_field       name of the SiteField<Principal> of principal strains ("strain")
//   modulus_field      name of a SiteField<double> of per-site E₀ in Pa ("youngs_modulus",
//                      which the substrate writes: its E, uniform or a gradient, §4.4.5)
//   perceived_modulus  E₀, Pa, when > 0: the cells perceive this E₀ instead of the field's
//                      (default 0 = read modulus_field); required when modulus_field is ""
//                      (was `youngs_modulus`, which read like the substrate's own key)
//   stiffening         "stretch" (eq. 2.9, default) | "stretch_and_compression" (§3.5)
//   stiffening_strain  ε_st, 1 (0.1)
//   response           "sigmoid" (default) | "saturating" | "linear" | "gaussian" |
//                      "sqrt_sigmoid"
//   threshold          E_θ, kPa (15)        sigmoid, saturating, sqrt_sigmoid
//   steepness          β, 1/kPa (0.5)       sigmoid, sqrt_sigmoid
//   saturation         α = E_max, kPa (30)  linear
//   peak               E_p, kPa (15)        gaussian
//   width              γ, kPa (2)           gaussian
//   site_rule          "target" (default) | "target_extension_source_retraction" (ch. 2)
//   retraction_factor  k, 1 (1; 0.5 or 2 in the ch. 3 variants)
//   cell_cell          "cancel" (default) | "both"
//
//   [energy.durotaxis]
//   type = "durotaxis"
//   lambda = 10
//   perceived_modulus = 12000   # or leave it out to perceive [substrate] youngs_modulus
//   site_rule = "target_extension_source_retraction"   # ch. 2
//
// A copy bias, not a term of H. ΔH_dir depends on the copy direction and on which neighbour is
// the source, so it is no difference H(after) − H(before) of any state function ("additional
// energy changes associated with the copy direction", §3.4.1, like chemotaxis). The sampler
// accepts on ΔH + ΔH_dir + Y; Hamiltonian::total_energy() and energy_breakdown() hold only
// the energy terms, the ledger's accepted_delta_energy stays H(end) − H(start), and the
// durotaxis work is summed apart (SweepStatistics::accepted_bias_work).
//
// Cost per call: no allocation, no virtual call; two h(E) evaluations per site used (one exp
// each for sigmoid/gaussian); a principal strain that does not stiffen uses h(E₀) computed
// once (scalar E₀ only). A cell–cell copy costs nothing with "cancel".
#pragma once

#include <string_view>
#include <vector>

#include "cellmatrix/core/tensor.hpp"
#include "cellmatrix/cpm/energy_term.hpp"
#include "cellmatrix/cpm/terms/register_terms.hpp"
#include "cellmatrix/lattice/site_field.hpp"

namespace cellmatrix {

enum class DurotaxisResponse { kSigmoid, kSaturating, kLinear, kGaussian, kSqrtSigmoid };
enum class DurotaxisSiteRule { kTarget, kTargetExtensionSourceRetraction };
enum class DurotaxisStiffening { kStretch, kStretchAndCompression };
enum class DurotaxisCellCell { kCancel, kBoth };

// All moduli in Pa, β in 1/Pa.
struct DurotaxisParams {
  std::vector<double> lambda;      // λ_dur per KindId (medium entry unused)
  double perceived_modulus = 0.0;  // E₀, Pa; used when the term gets no modulus field
  DurotaxisStiffening stiffening = DurotaxisStiffening::kStretch;
  double stiffening_strain = 0.1;  // ε_st
  DurotaxisResponse response = DurotaxisResponse::kSigmoid;
  double threshold = 15e3;    // E_θ, Pa
  double steepness = 0.5e-3;  // β, 1/Pa
  double saturation = 30e3;   // α, Pa
  double peak = 15e3;         // E_p, Pa
  double width = 2e3;         // γ, Pa
  DurotaxisSiteRule site_rule = DurotaxisSiteRule::kTarget;
  double retraction_factor = 1.0;  // k
  DurotaxisCellCell cell_cell = DurotaxisCellCell::kCancel;
};

class DurotaxisBias final : public CopyBias {
 public:
  // strain (and modulus, if not null) must outlive the bias; modulus = per-site E₀ in Pa.
  DurotaxisBias(DurotaxisParams params, const SiteField<Principal>& strain,
                const SiteField<double>* modulus = nullptr);
  std::string_view name() const override { return "durotaxis"; }
  double bias(const CopyAttempt& attempt, const CpmState& state) const override;

  // The pieces, exposed for tests and plots (fig. 2.11).
  double response(double modulus) const;                               // h(E), E in Pa
  double perceived_modulus(double strain, double base_modulus) const;  // E(ε), eq. 2.9
  // D(site) for a copy direction (dx, dy) ≠ 0; site must be a real index.
  double drive(SiteIndex site, int dx, int dy) const;

 private:
  double response_of_strain(double strain, double base_modulus) const;
  bool stiffens(double strain) const {
    return strain > 0.0 || (compression_stiffens_ && strain < 0.0);
  }

  DurotaxisParams params_;
  const SiteField<Principal>& strain_;
  const SiteField<double>* modulus_;
  bool compression_stiffens_;
  bool source_for_retraction_;
  bool cell_cell_both_;
  double inverse_stiffening_strain_;
  double inverse_saturation_;
  double inverse_threshold_;
  double inverse_two_width_squared_;
  double base_response_;  // h(E₀) for the scalar E₀ (unused with a modulus field)
};

// The registry entry of type "durotaxis": the spec above, kPa → Pa, and the fields looked up
// in TermContext::fields (a missing or mistyped field is an InputError naming its key).
EnergyTermFactory durotaxis_term_factory();

}  // namespace cellmatrix
