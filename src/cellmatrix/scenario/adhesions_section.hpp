// The [adhesions] section: focal adhesions of thesis chapter 4 (model-spec §5).
//
//   [adhesions]
//   preset = "original"        # original (FA-CPM-FEM code) | thesis (text and table 4.1)
//   motor_velocity = 100       # v₀, nm/s (fig. 4.4: 10, 100, 1000)
//   growth_rate = 0            # γ, 1/s; 0 = the preset's (original 0.01, thesis 0.05)
//   integrator = "explicit_euler"   # explicit_euler (original) | exponential
//   fa_time = 10               # t_FA, s per MCS
//   fa_time_step = 0.01        # Δt_FA, s
//   max_bound_per_cell = 0     # N_m in the preset's units; 0 = the preset's (durotaxis: 1e7)
//   reseed = "preset"          # preset | original | thesis
//
// With [adhesions] the per-MCS phases become stall_forces → adhesions → solve → strain →
// cpm_sweep → reseed; [traction] then gives the stall forces (FMA with line of sight and
// divide_by_area, μ = 1 nN/µm, t = 1 µm in the original).
#pragma once

#include "cellmatrix/adhesions/focal_adhesion_model.hpp"
#include "cellmatrix/core/param_spec.hpp"
#include "cellmatrix/core/param_values.hpp"
#include "cellmatrix/scenario/scenario.hpp"
#include "cellmatrix/scenario/simulation_parts.hpp"

namespace cellmatrix {

const ObjectSpec& adhesions_spec();
FocalAdhesionParams adhesion_params_from(const ParamValues& values);

// [adhesions]' hooks (section_registry.hpp): the model and its "adhesion_size" field (which
// the yield energy reads) after the substrate, whose stiffness diagonal it needs; handed to
// the Simulation, seeded, and re-seeding nascent adhesions after each CPM sweep. The stall
// force and growth phases are [traction]'s (traction_section.hpp).
void add_adhesions(const Scenario& s, SimulationParts& parts);
void attach_adhesions(const Scenario& s, SimulationParts& parts, Simulation& simulation);

}  // namespace cellmatrix
