#include "cellmatrix/cpm/terms/register_terms.hpp"

#include <fmt/format.h>

#include <type_traits>

#include "cellmatrix/cpm/terms/adhesion_term.hpp"
#include "cellmatrix/cpm/terms/area_terms.hpp"
#include "cellmatrix/cpm/terms/chemical_terms.hpp"
#include "cellmatrix/cpm/terms/durotaxis_term.hpp"
#include "cellmatrix/cpm/terms/kind_params.hpp"

namespace cellmatrix {
namespace {

ParamSpec lambda_spec(const std::string& doc) {
  // 1e12: far above any thesis value (ch. 2: 500) and low enough that λ·a² stays finite on
  // any lattice the lattice bounds allow.
  return {"lambda", ParamType::kRealPerKind, "energy", 0.0, 1e12, "", doc, {}};
}

// λ((a − A)/A)² divides by A: every kind it acts on (λ > 0) needs a target area (0 made every
// ΔH nan, so that nothing moved).
void require_target_areas(const ParamValues& v, const CellRegistry& cells,
                          const std::vector<double>& lambda) {
  const auto& kinds = cells.kinds();
  for (std::size_t k = 1; k < kinds.size() && k < lambda.size(); ++k) {
    if (lambda[k] > 0 && !(kinds[k].target_area >= 1)) {
      throw v.error("lambda", "'" + v.path() +
                                  "' (area_relative) divides by the target area, "
                                  "and kind '" +
                                  kinds[k].name + "' has target_area = " +
                                  fmt::format("{:g}", kinds[k].target_area) +
                                  " (give it a target area of at least 1 site, or use "
                                  "area_absolute or compression)");
    }
  }
}

template <class Law>
EnergyTermFactory area_factory(std::string doc, std::string lambda_doc) {
  return {{std::string(Law::kName), std::move(doc), {lambda_spec(lambda_doc)}},
          [](const ParamValues& v, const TermContext& ctx) -> HamiltonianParts {
            Law law;
            law.lambda = per_kind_values(v, "lambda", ctx.cells);
            if constexpr (std::is_same_v<Law, RelativeAreaLaw>) {
              require_target_areas(v, ctx.cells, law.lambda);
            }
            return {std::make_unique<CellAreaTerm<Law>>(std::move(law)), nullptr};
          }};
}

std::vector<EnergyTermFactory> build_registry() {
  std::vector<EnergyTermFactory> registry;

  std::vector<ParamSpec> adhesion_params = {
      {"J",
       ParamType::kKindPairTable,
       "energy per neighbour pair",
       std::nullopt,
       std::nullopt,
       "",
       "contact energy J(τ, τ′) per unordered pair of kinds, e.g. { \"cell:medium\" = 1.25 }",
       {}}};
  for (ParamSpec& p : neighbourhood_specs(2)) adhesion_params.push_back(std::move(p));
  adhesion_params.push_back(
      {"include_centre",
       ParamType::kBoolean,
       "",
       std::nullopt,
       std::nullopt,
       "false",
       "ΔH also visits the target site, adding J(τ_s, τ_t) to every copy (the ch. 4 original's "
       "disc r = 10; neighbourhood = \"disc\" only)",
       {}});
  registry.push_back(
      {{"adhesion", "contact energy Σ J(τ,τ′)(1−δ(σ,σ′)) over neighbour pairs (eq. 1.1, 2.1, 4.2)",
        std::move(adhesion_params)},
       [](const ParamValues& v, const TermContext& ctx) -> HamiltonianParts {
         AdhesionParams params{kind_pair_matrix(v, "J", ctx.cells), neighbourhood_from(v)};
         const bool include_centre = v.boolean("include_centre");
         if (params.neighbourhood.reach() > ctx.lattice.halo()) {
           throw v.error("order", "neighbourhood reaches beyond the lattice halo");
         }
         if (include_centre && v.text("neighbourhood") != "disc") {
           throw v.error("include_centre",
                         "include_centre = true needs neighbourhood = \"disc\" (the ch. 4 "
                         "original's disc with its centre)");
         }
         HamiltonianParts parts;
         if (include_centre) {
           parts.bias =
               std::make_unique<AdhesionCentreBias>(params.contact_energy, ctx.cells.kind_count());
         }
         parts.term =
             std::make_unique<AdhesionTerm>(std::move(params), ctx.lattice, ctx.cells.kind_count());
         return parts;
       }});

  registry.push_back(area_factory<AbsoluteAreaLaw>(
      "absolute area constraint λ(a−A)² (eq. 1.1, 6.7)", "λ, per unit area² (ch. 6: 50)"));
  registry.push_back(area_factory<RelativeAreaLaw>(
      "relative area constraint λ((a−A)/A)² (eq. 2.1, 3.1)", "λ (ch. 2: 500, ch. 3: 250/500)"));
  registry.push_back(
      area_factory<CompressionLaw>("compression λa² (eq. 4.2)", "λ, per site² (ch. 4: 2e-4)"));
  registry.push_back(
      {{"cell_matrix_adhesion",
        "saturating cell–matrix adhesion −λ_C·a/(A_h + a) (eq. 4.2)",
        {lambda_spec("λ_C (ch. 4: 600)"),
         {"half_area",
          ParamType::kRealPerKind,
          "sites",
          1e-9,
          std::nullopt,
          "1000",
          "A_h, the area at which the adhesion energy is half its maximum (ch. 4: 1000)",
          {}}}},
       [](const ParamValues& v, const TermContext& ctx) -> HamiltonianParts {
         CellMatrixAdhesionLaw law;
         law.lambda = per_kind_values(v, "lambda", ctx.cells);
         law.half_area = per_kind_values(v, "half_area", ctx.cells);
         return {std::make_unique<CellAreaTerm<CellMatrixAdhesionLaw>>(std::move(law)), nullptr};
       }});
  registry.push_back(durotaxis_term_factory());
  registry.push_back(chemoinhibition_term_factory());
  registry.push_back(chemotaxis_term_factory());
  return registry;
}

}  // namespace

std::vector<ParamSpec> neighbourhood_specs(int default_order) {
  return {{"neighbourhood",
           ParamType::kChoice,
           "",
           std::nullopt,
           std::nullopt,
           "\"order\"",
           "stencil kind: the first `order` distance shells, or a disc of `radius`",
           {"order", "disc"}},
          {"order",
           ParamType::kInteger,
           "1",
           1.0,
           10.0,
           std::to_string(default_order),
           "neighbourhood order (1 = von Neumann, 2 = Moore, 10 = 56 sites)",
           {}},
          {"radius",
           ParamType::kReal,
           "sites",
           1.0,
           10.0,
           "10",
           "disc radius for neighbourhood = \"disc\" (all sites with 0 < d ≤ r)",
           {}}};
}

Neighbourhood neighbourhood_from(const ParamValues& values) {
  if (values.text("neighbourhood") == "disc") return Neighbourhood::disc(values.real("radius"));
  return Neighbourhood::of_order(static_cast<int>(values.integer("order")));
}

const std::vector<EnergyTermFactory>& energy_term_registry() {
  static const std::vector<EnergyTermFactory> registry = build_registry();
  return registry;
}

const EnergyTermFactory* find_energy_term(const std::string& type) {
  for (const EnergyTermFactory& f : energy_term_registry()) {
    if (f.spec.type == type) return &f;
  }
  return nullptr;
}

}  // namespace cellmatrix
