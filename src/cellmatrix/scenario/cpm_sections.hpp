// The build hooks of the CPM's sections (section_registry.cpp): [lattice] with [[kinds]] makes
// the CPM state, [cpm] adds the constraints and the sweep, [energy.NAME] and [yield] fill the
// Hamiltonian, [[init]] places the cells.
#pragma once

#include "cellmatrix/scenario/scenario.hpp"
#include "cellmatrix/scenario/simulation_parts.hpp"

namespace cellmatrix {

void build_cpm_state(const Scenario& s, SimulationParts& parts);                        // [lattice]
void add_cpm_constraints(const Scenario& s, SimulationParts& parts);                    // [cpm]
void add_cpm_sweep(const Scenario& s, SimulationParts& parts, Simulation& simulation);  // [cpm]
void add_energy_terms(const Scenario& s, SimulationParts& parts);    // [energy.NAME]
void set_yield_energy(const Scenario& s, SimulationParts& parts);    // [yield]
void apply_initialisers(const Scenario& s, SimulationParts& parts);  // [[init]]

}  // namespace cellmatrix
