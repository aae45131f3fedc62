// The [proliferation] section (coupling/cell_division.hpp): target-area growth and division
// along the short axis, per cell kind.
//
//   [proliferation]
//   growth_rate = { epithelial = 0.05 }    # sites/MCS added to the target area (one number:
//                                          # every kind)
//   division_area = { epithelial = 100 }   # sites: a cell this large divides (0: never)
#pragma once

#include "cellmatrix/core/param_spec.hpp"
#include "cellmatrix/scenario/scenario.hpp"
#include "cellmatrix/scenario/simulation_parts.hpp"

namespace cellmatrix {

const ObjectSpec& proliferation_spec();

// [proliferation]'s wire hook: the proliferation phase after the CPM sweep. Refused with
// [adhesions] (the integrin pool is per cell and has no rule for a division).
void add_proliferation(const Scenario& s, SimulationParts& parts, Simulation& simulation);

}  // namespace cellmatrix
