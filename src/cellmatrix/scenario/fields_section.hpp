// [fields.NAME] tables: chemical fields (thesis ch. 6, eq. 6.4/6.10), each a named lattice
// field that terms read (`field = "NAME"`) and a phase that advances it every MCS.
//
//   [fields.inhibitor]
//   diffusion = 1.5e-12          # D, m²/s (table 6.1: 15·10⁻¹³ m²/s)
//   secretion = 5e-4             # α per cell kind, concentration/s
//   decay = 5e-3                 # ε, 1/s
//   decay_region = "medium"      # medium | cells | everywhere
//   boundary = "sink"            # sink (c = 0 beyond the lattice, ch. 6) | no_flux
//   scheme = "explicit"          # explicit (forward Euler) | implicit (backward Euler, CG)
//   on_unstable = "error"        # error | substep: explicit steps beyond the stability limit
//   time_step = 0.2              # s
//   steps_per_mcs = 15
//   start_mcs = 0                # MCS from which the field runs (ch. 6: 100)
#pragma once

#include "cellmatrix/core/param_spec.hpp"
#include "cellmatrix/core/param_values.hpp"
#include "cellmatrix/coupling/field_phase.hpp"
#include "cellmatrix/scenario/scenario.hpp"
#include "cellmatrix/scenario/simulation_parts.hpp"

namespace cellmatrix {

const ObjectSpec& field_spec();
// Adds the field `name` to `fields` and returns its phase.
std::unique_ptr<FieldPhase> build_field(const std::string& name, const ParamValues& values,
                                        const CpmState& state, FieldRegistry& fields);

// [fields.NAME]'s hook (section_registry.hpp): each field and its reaction–diffusion phase
// (after the substrate's and adhesions' fields, before the terms that read it).
void add_fields(const Scenario& s, SimulationParts& parts);

}  // namespace cellmatrix
