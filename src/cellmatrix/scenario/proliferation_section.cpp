#include "cellmatrix/scenario/proliferation_section.hpp"

#include <memory>

#include "cellmatrix/coupling/cell_division.hpp"
#include "cellmatrix/cpm/terms/kind_params.hpp"

namespace cellmatrix {

const ObjectSpec& proliferation_spec() {
  static const ObjectSpec s{
      "proliferation",
      "target-area growth A ← min(A + g, A_div) and division across the long axis at A_div "
      "(issue 17, ch. 6 discussion)",
      {make_param("growth_rate", ParamType::kRealPerKind, "sites/MCS", 0.0, 1e6, "0",
                  "g: sites added to a cell's target area every MCS, up to division_area"),
       make_param("division_area", ParamType::kRealPerKind, "sites", 0.0, 1e12, "0",
                  "A_div: a cell whose area reaches it splits across its long axis; each "
                  "daughter gets half the target area (0: never divides)")}};
  return s;
}

void add_proliferation(const Scenario& s, SimulationParts& parts, Simulation& simulation) {
  const ParamValues& v = *s.optional_values("proliferation");
  if (s.adhesions() != nullptr) {
    throw v.error("division_area",
                  "[proliferation] cannot be combined with [adhesions]: the integrin pool is "
                  "kept per cell and has no rule for a division");
  }
  const CellRegistry& cells = simulation.state().cells();
  ProliferationParams params{per_kind_values(v, "growth_rate", cells),
                             per_kind_values(v, "division_area", cells),
                             s.cpm().text("connectivity") != "von_neumann"};
  parts.add_phase(PhaseStage::kAfterSweep, std::make_unique<ProliferationPhase>(std::move(params)));
}

}  // namespace cellmatrix
