// [traction]'s hook (section_registry.hpp): the mechanics phases that open every MCS.
//   - Without focal adhesions (§2.4.3): traction from the current cells → solve → strains.
//   - With them (model-spec §5): stall forces → force build-up and cluster growth over t_FA →
//     solve with the built-up forces → strains and stresses.
// Run after [substrate] and [adhesions] have handed their parts to the Simulation.
#pragma once

#include "cellmatrix/scenario/scenario.hpp"
#include "cellmatrix/scenario/simulation_parts.hpp"

namespace cellmatrix {

void add_traction_phases(const Scenario& s, SimulationParts& parts, Simulation& simulation);

}  // namespace cellmatrix
