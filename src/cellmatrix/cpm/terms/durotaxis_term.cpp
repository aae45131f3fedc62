#include "cellmatrix/cpm/terms/durotaxis_term.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "cellmatrix/cpm/terms/field_lookup.hpp"
#include "cellmatrix/cpm/terms/kind_params.hpp"

namespace cellmatrix {

DurotaxisBias::DurotaxisBias(DurotaxisParams params, const SiteField<Principal>& strain,
                             const SiteField<double>* modulus)
    : params_(std::move(params)),
      strain_(strain),
      modulus_(modulus),
      compression_stiffens_(params_.stiffening == DurotaxisStiffening::kStretchAndCompression),
      source_for_retraction_(params_.site_rule ==
                             DurotaxisSiteRule::kTargetExtensionSourceRetraction),
      cell_cell_both_(params_.cell_cell == DurotaxisCellCell::kBoth),
      inverse_stiffening_strain_(1.0 / params_.stiffening_strain),
      inverse_saturation_(1.0 / params_.saturation),
      inverse_threshold_(1.0 / params_.threshold),
      inverse_two_width_squared_(1.0 / (2.0 * params_.width * params_.width)),
      base_response_(0.0) {
  if (params_.lambda.empty()) throw std::invalid_argument("durotaxis: λ per kind is empty");
  if (!(params_.stiffening_strain > 0.0)) {
    throw std::invalid_argument("durotaxis: stiffening strain must be > 0");
  }
  if (!(params_.threshold > 0.0) || !(params_.saturation > 0.0) || !(params_.width > 0.0)) {
    throw std::invalid_argument("durotaxis: threshold, saturation and width must be > 0");
  }
  if (modulus_ == nullptr && !(params_.perceived_modulus > 0.0)) {
    throw std::invalid_argument("durotaxis: Young's modulus must be > 0");
  }
  if (modulus_ != nullptr &&
      modulus_->geometry().padded_size() != strain_.geometry().padded_size()) {
    throw std::invalid_argument("durotaxis: modulus and strain fields differ in size");
  }
  if (modulus_ == nullptr) base_response_ = response(params_.perceived_modulus);
}

double DurotaxisBias::response(double modulus) const {
  switch (params_.response) {
    case DurotaxisResponse::kSigmoid:
      return 1.0 / (1.0 + std::exp(-params_.steepness * (modulus - params_.threshold)));
    case DurotaxisResponse::kSaturating: {
      const double r = modulus * inverse_threshold_;
      return r / (1.0 + r);
    }
    case DurotaxisResponse::kLinear:
      return std::min(modulus * inverse_saturation_, 1.0);
    case DurotaxisResponse::kGaussian: {
      const double d = modulus - params_.peak;
      return std::exp(-d * d * inverse_two_width_squared_);
    }
    case DurotaxisResponse::kSqrtSigmoid: {
      const double x = params_.steepness * (modulus - params_.threshold);
      return 0.5 * (1.0 + x / std::sqrt(1.0 + x * x));
    }
  }
  return 0.0;  // unreachable
}

double DurotaxisBias::perceived_modulus(double strain, double base_modulus) const {
  if (!stiffens(strain)) return base_modulus;
  return base_modulus * (1.0 + std::abs(strain) * inverse_stiffening_strain_);
}

double DurotaxisBias::response_of_strain(double strain, double base_modulus) const {
  if (stiffens(strain)) {
    return response(base_modulus * (1.0 + std::abs(strain) * inverse_stiffening_strain_));
  }
  return modulus_ == nullptr ? base_response_ : response(base_modulus);
}

double DurotaxisBias::drive(SiteIndex site, int dx, int dy) const {
  const Principal& p = strain_[site];
  const double base = modulus_ == nullptr ? params_.perceived_modulus : (*modulus_)[site];
  const double h1 = response_of_strain(p.first, base);
  const double h2 = response_of_strain(p.second, base);
  // v₁ = (cos, sin), v₂ = (−sin, cos); (v·v_m)² = (v·d)²/|d|².
  const double x = static_cast<double>(dx);
  const double y = static_cast<double>(dy);
  const double along1 = p.cos * x + p.sin * y;
  const double along2 = p.cos * y - p.sin * x;
  return (h1 * along1 * along1 + h2 * along2 * along2) / (x * x + y * y);
}

double DurotaxisBias::bias(const CopyAttempt& attempt, const CpmState& state) const {
  const bool extension = attempt.source_cell != kMediumCell;
  const bool retraction = attempt.target_cell != kMediumCell;
  if (extension == retraction) {
    // Cell–cell copy (g = 0 unless "both"), or medium–medium (never evaluated).
    if (!extension || !cell_cell_both_) return 0.0;
  }
  const KindId* kind_of = state.cells().kind_table();
  double delta = 0.0;
  double target_drive = 0.0;
  if (extension) {
    target_drive = drive(attempt.target, attempt.dx, attempt.dy);
    delta -= params_.lambda[kind_of[attempt.source_cell]] * target_drive;
  }
  if (retraction) {
    double d = 0.0;
    if (source_for_retraction_) {
      d = drive(state.lattice().real_site(attempt.source), attempt.dx, attempt.dy);
    } else {
      d = extension ? target_drive : drive(attempt.target, attempt.dx, attempt.dy);
    }
    delta += params_.retraction_factor * params_.lambda[kind_of[attempt.target_cell]] * d;
  }
  return delta;
}

namespace {

// "energy.durotaxis.strain_field": the dotted key, so that the message names it.
template <class Enum>
Enum choice_of(const ParamValues& values, const std::string& key,
               const std::vector<std::pair<std::string, Enum>>& table) {
  const std::string text = values.text(key);
  for (const auto& [name, value] : table) {
    if (name == text) return value;
  }
  throw values.error(key, "'" + full_key(values, key) + "': unknown choice \"" + text + "\"");
}

// Short forms of make_param for this term's many parameters (no upper bounds; quoted
// string and choice defaults).
ParamSpec real_spec(std::string key, std::string unit, std::optional<double> min,
                    std::string default_toml, std::string doc) {
  return make_param(std::move(key), ParamType::kReal, std::move(unit), min, std::nullopt,
                    std::move(default_toml), std::move(doc));
}

ParamSpec choice_spec(std::string key, std::string default_choice, std::string doc,
                      std::vector<std::string> choices) {
  return make_param(std::move(key), ParamType::kChoice, "", std::nullopt, std::nullopt,
                    "\"" + default_choice + "\"", std::move(doc), std::move(choices));
}

ParamSpec string_spec(std::string key, std::string default_text, std::string doc) {
  return make_param(std::move(key), ParamType::kString, "", std::nullopt, std::nullopt,
                    "\"" + default_text + "\"", std::move(doc));
}

constexpr double kPascalPerKilopascal = 1e3;

}  // namespace

EnergyTermFactory durotaxis_term_factory() {
  std::vector<ParamSpec> params = {
      {"lambda",
       ParamType::kRealPerKind,
       "energy",
       0.0,
       1e12,  // as the area terms' λ: far above the thesis's values, ΔH stays finite
       "",
       "λ_dur, strength of the strain bias (ch. 2: 10, ch. 3: 24)",
       {}},
      string_spec("strain_field", "strain",
                  "SiteField<Principal> of principal strains and directions per site"),
      real_spec("perceived_modulus", "Pa", 0.0, "0",
                "E₀ the cells perceive, overriding the substrate's; 0 = the substrate's own E "
                "per site (modulus_field)"),
      string_spec("modulus_field", "youngs_modulus",
                  "SiteField<double> of per-site E₀ in Pa, read when perceived_modulus = 0 (the "
                  "substrate writes \"youngs_modulus\")"),
      choice_spec("stiffening", "stretch",
                  "perceived stiffening by stretch only (eq. 2.9) or also by compression (§3.5)",
                  {"stretch", "stretch_and_compression"}),
      real_spec("stiffening_strain", "1", 1e-12, "0.1", "ε_st of eq. 2.9"),
      choice_spec("response", "sigmoid", "h(E) of fig. 2.11",
                  {"sigmoid", "saturating", "linear", "gaussian", "sqrt_sigmoid"}),
      real_spec("threshold", "kPa", 1e-9, "15", "E_θ (sigmoid, saturating, sqrt_sigmoid)"),
      real_spec("steepness", "1/kPa", 0.0, "0.5", "β (sigmoid, sqrt_sigmoid)"),
      real_spec("saturation", "kPa", 1e-9, "30", "α = E_max of the linear response"),
      real_spec("peak", "kPa", std::nullopt, "15", "E_p, centre of the gaussian response"),
      real_spec("width", "kPa", 1e-9, "2", "γ, width of the gaussian response"),
      choice_spec("site_rule", "target",
                  "strain of the target site for both (ch. 3), or of the source for retractions "
                  "(ch. 2)",
                  {"target", "target_extension_source_retraction"}),
      real_spec("retraction_factor", "1", 0.0, "1",
                "k: ΔH_retraction = −k·ΔH_extension (ch. 3: 0.5 or 2)"),
      choice_spec("cell_cell", "cancel",
                  "cell–cell copies: g = 0 (ch. 3), or extension and retraction parts both",
                  {"cancel", "both"}),
  };
  return {{"durotaxis",
           "strain-biased copies −g·λ·Σ h(E(εᵢ))(vᵢ·v_m)² (eq. 2.8, 2.9, 3.2); directional, not "
           "part of H",
           std::move(params),
           {{"youngs_modulus", "perceived_modulus"}}},
          [](const ParamValues& v, const TermContext& ctx) -> HamiltonianParts {
            DurotaxisParams p;
            p.lambda = per_kind_values(v, "lambda", ctx.cells);
            p.perceived_modulus = v.real("perceived_modulus");
            p.stiffening = choice_of<DurotaxisStiffening>(
                v, "stiffening",
                {{"stretch", DurotaxisStiffening::kStretch},
                 {"stretch_and_compression", DurotaxisStiffening::kStretchAndCompression}});
            p.stiffening_strain = v.real("stiffening_strain");
            p.response =
                choice_of<DurotaxisResponse>(v, "response",
                                             {{"sigmoid", DurotaxisResponse::kSigmoid},
                                              {"saturating", DurotaxisResponse::kSaturating},
                                              {"linear", DurotaxisResponse::kLinear},
                                              {"gaussian", DurotaxisResponse::kGaussian},
                                              {"sqrt_sigmoid", DurotaxisResponse::kSqrtSigmoid}});
            p.threshold = v.real("threshold") * kPascalPerKilopascal;
            p.steepness = v.real("steepness") / kPascalPerKilopascal;
            p.saturation = v.real("saturation") * kPascalPerKilopascal;
            p.peak = v.real("peak") * kPascalPerKilopascal;
            p.width = v.real("width") * kPascalPerKilopascal;
            p.site_rule = choice_of<DurotaxisSiteRule>(
                v, "site_rule",
                {{"target", DurotaxisSiteRule::kTarget},
                 {"target_extension_source_retraction",
                  DurotaxisSiteRule::kTargetExtensionSourceRetraction}});
            p.retraction_factor = v.real("retraction_factor");
            p.cell_cell = choice_of<DurotaxisCellCell>(
                v, "cell_cell",
                {{"cancel", DurotaxisCellCell::kCancel}, {"both", DurotaxisCellCell::kBoth}});

            const SiteField<Principal>& strain =
                field_named<Principal>(v, "strain_field", ctx, "principal strains");
            // By default the per-site modulus of the substrate (so that
            // substrate.youngs_modulus is the one key to vary, gradients included); an explicit
            // perceived_modulus overrides it, for cells that perceive another E₀ than the
            // substrate's (or a term without a substrate).
            const SiteField<double>* modulus = nullptr;
            if (!(p.perceived_modulus > 0.0)) {
              if (v.text("modulus_field").empty()) {
                throw v.error("perceived_modulus", "'" + full_key(v, "perceived_modulus") +
                                                       "' (Pa) is required when modulus_field "
                                                       "is empty");
              }
              modulus = &field_named<double>(v, "modulus_field", ctx, "Young's moduli in Pa");
            }
            return {nullptr, std::make_unique<DurotaxisBias>(std::move(p), strain, modulus)};
          }};
}

}  // namespace cellmatrix
