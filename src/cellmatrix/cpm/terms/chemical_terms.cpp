#include "cellmatrix/cpm/terms/chemical_terms.hpp"

#include "cellmatrix/cpm/terms/field_lookup.hpp"

namespace cellmatrix {
namespace {

ParamSpec field_spec() {
  return make_param("field", ParamType::kString, "", std::nullopt, std::nullopt, "",
                    "name of the chemical field (a [fields.NAME] table)");
}

}  // namespace

EnergyTermFactory chemoinhibition_term_factory() {
  return {{"chemoinhibition",
           "extensions inhibited by a chemical: +χ·c(x′) (eq. 6.2, 6.11); directional, no H",
           {field_spec(),
            make_param("chi", ParamType::kReal, "energy per concentration", 0.0, std::nullopt, "",
                       "χ (ch. 6: 250)"),
            make_param("cell_cell", ParamType::kBoolean, "", std::nullopt, std::nullopt, "false",
                       "also inhibit extensions into other cells (§6.3.3)")}},
          [](const ParamValues& v, const TermContext& ctx) -> HamiltonianParts {
            return {nullptr, std::make_unique<ChemoinhibitionBias>(
                                 v.real("chi"), v.boolean("cell_cell"),
                                 field_named<double>(v, "field", ctx, "concentrations"))};
          }};
}

EnergyTermFactory chemotaxis_term_factory() {
  return {{"chemotaxis",
           "extensions up a gradient: −λ_c·(c(x′) − c(x)) (Merks et al. 2008); directional",
           {field_spec(),
            make_param("lambda", ParamType::kReal, "energy per concentration", -1e12, 1e12, "",
                       "λ_c (negative: chemorepulsion)"),
            make_param("contact_inhibited", ParamType::kBoolean, "", std::nullopt, std::nullopt,
                       "false", "only extensions into the medium count")}},
          [](const ParamValues& v, const TermContext& ctx) -> HamiltonianParts {
            return {nullptr, std::make_unique<ChemotaxisBias>(
                                 v.real("lambda"), v.boolean("contact_inhibited"),
                                 field_named<double>(v, "field", ctx, "concentrations"))};
          }};
}

}  // namespace cellmatrix
