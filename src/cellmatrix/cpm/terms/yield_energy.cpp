#include "cellmatrix/cpm/terms/yield_energy.hpp"

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cellmatrix/cpm/terms/field_lookup.hpp"

namespace cellmatrix {

FocalAdhesionYield::FocalAdhesionYield(FocalAdhesionYieldParams params,
                                       const SiteField<double>& adhesion,
                                       const SiteField<double>* stress)
    : params_(params),
      adhesion_(adhesion),
      stress_(stress),
      denominator_offset_(params.denominator == YieldDenominator::kOriginal
                              ? params.half_size - 2.0 * params.nascent_size
                              : params.half_size) {
  if (!(params_.lambda >= 0.0)) throw std::invalid_argument("focal_adhesion: λ_N must be >= 0");
  if (!(params_.nascent_size >= 0.0)) {
    throw std::invalid_argument("focal_adhesion: N₀ must be >= 0");
  }
  if (!(params_.half_size >= 0.0)) throw std::invalid_argument("focal_adhesion: N_h must be >= 0");
  if (params_.denominator == YieldDenominator::kOriginal &&
      !(params_.half_size >= params_.nascent_size)) {
    throw std::invalid_argument(
        "focal_adhesion: N_h must be >= N₀ with the original denominator N_h − 2N₀ + N");
  }
  if (!(params_.stress_half > 0.0)) throw std::invalid_argument("focal_adhesion: σ_h must be > 0");
  if (!(params_.reinforcement >= 0.0)) {
    throw std::invalid_argument("focal_adhesion: p must be >= 0");
  }
  if (params_.reinforcement > 0.0 && stress_ == nullptr) {
    throw std::invalid_argument("focal_adhesion: p > 0 needs a hydrostatic stress field");
  }
  if (stress_ != nullptr &&
      stress_->geometry().padded_size() != adhesion_.geometry().padded_size()) {
    throw std::invalid_argument("focal_adhesion: adhesion and stress fields differ in size");
  }
}

double FocalAdhesionYield::yield_of(double adhesion_size, double hydrostatic_stress) const {
  if (!(adhesion_size > params_.nascent_size)) return 0.0;  // also NaN: no adhesion
  // D = N_h − 2N₀ + N > N_h − N₀ ≥ 0 (original), D = N_h + N > N₀ ≥ 0 (thesis).
  double y = params_.lambda * (adhesion_size - params_.nascent_size) /
             (denominator_offset_ + adhesion_size);
  if (params_.reinforcement != 0.0) {
    const double g = hydrostatic_stress > 0.0 ? hydrostatic_stress : 0.0;  // eq. 4.12
    y *= 1.0 + params_.reinforcement * g / (params_.stress_half + g);
  }
  return y;
}

double FocalAdhesionYield::yield_energy(const CopyAttempt& attempt, const CpmState&) const {
  // Only a retraction into the matrix: target a cell, source medium (model-spec §0).
  if (attempt.target_cell == kMediumCell || attempt.source_cell != kMediumCell) return 0.0;
  const SiteIndex site = attempt.target;  // always a real site
  return yield_of(adhesion_[site], stress_ != nullptr ? (*stress_)[site] : 0.0);
}

YieldFactory focal_adhesion_yield_factory() {
  std::vector<ParamSpec> params = {
      make_param("lambda", ParamType::kReal, "energy", 0.0, std::nullopt, "4",
                 "λ_N, focal adhesion strength"),
      make_param("nascent_size", ParamType::kReal, "integrins", 0.0, std::nullopt, "50",
                 "N₀, size of a nascent adhesion (original units of 100; thesis 5000)"),
      make_param("half_size", ParamType::kReal, "integrins", 0.0, std::nullopt, "200",
                 "N_h, saturation size of the adhesion strength (units of N₀; thesis 20000)"),
      make_param("stress_half", ParamType::kReal, "Pa", 1e-9, std::nullopt, "5000",
                 "σ_h, hydrostatic stress of half the reinforcement"),
      make_param("reinforcement", ParamType::kReal, "1", 0.0, 1.0, "1",
                 "p: matrix-stress reinforcement, 0 = model M1, 1 = M2 (eq. 4.13)"),
      make_param("denominator", ParamType::kChoice, "", std::nullopt, std::nullopt, "\"original\"",
                 "D = N_h − 2N₀ + N (\"original\", the FA code) or N_h + N (\"thesis\", eq. 4.3)",
                 {"original", "thesis"}),
      make_param("adhesion_field", ParamType::kString, "", std::nullopt, std::nullopt,
                 "\"adhesion_size\"",
                 "SiteField<double> of focal-adhesion cluster sizes N per site"),
      make_param("stress_field", ParamType::kString, "", std::nullopt, std::nullopt,
                 "\"hydrostatic_stress\"",
                 "SiteField<double> of the hydrostatic stress in Pa (eq. 4.12); read only "
                 "when reinforcement > 0"),
  };
  return {{"focal_adhesion",
           "yield λ_N(N−N₀)/D·(1 + p·g/(σ_h+g)) on retracting a cell site into the matrix "
           "(eq. 4.3, 4.13)",
           std::move(params)},
          [](const ParamValues& v, const TermContext& ctx) -> std::unique_ptr<YieldEnergy> {
            FocalAdhesionYieldParams p;
            p.lambda = v.real("lambda");
            p.nascent_size = v.real("nascent_size");
            p.half_size = v.real("half_size");
            p.stress_half = v.real("stress_half");
            p.reinforcement = v.real("reinforcement");
            p.denominator = v.text("denominator") == "thesis" ? YieldDenominator::kThesis
                                                              : YieldDenominator::kOriginal;
            if (p.denominator == YieldDenominator::kOriginal && p.half_size < p.nascent_size) {
              throw v.error("half_size", "'" + full_key(v, "half_size") +
                                             "' must be >= nascent_size with the original "
                                             "denominator N_h − 2N₀ + N");
            }
            const SiteField<double>& adhesion =
                field_named<double>(v, "adhesion_field", ctx, "focal-adhesion sizes");
            const SiteField<double>* stress = nullptr;
            if (p.reinforcement > 0.0) {
              stress = &field_named<double>(v, "stress_field", ctx, "hydrostatic stresses in Pa");
            }
            return std::make_unique<FocalAdhesionYield>(p, adhesion, stress);
          }};
}

}  // namespace cellmatrix
