// The [substrate] and [traction] sections of a scenario (thesis §2.4.2–2.4.3, §3.4, §4.4.5).
//
//   [substrate]
//   youngs_modulus = 10000      # Pa (E₀ of a gradient)
//   poisson_ratio = 0.45
//   modulus = "uniform"         # uniform | gradient | file
//   gradient_slope = 20         # Pa/µm:  E(x) = max(1 Pa, E₀ + slope·(x − x₀))
//   gradient_origin = 250       # µm (x₀), x = element index · spacing
//   modulus_file = ""           # CSV of E in Pa per site (first line = top row)
//   boundary = "fixed"          # fixed (u = 0 on the border) | stretch (uniaxial, ch. 3)
//   stretch_stress = 0          # Pa
//   stretch_angle_deg = 0       # θ: stress along (−sin θ, cos θ); 0° pulls along y
//   stretch_biaxial_ratio = 0   # σ⊥/σ∥ (1 = equibiaxial)
//   stretch_cyclic_stress = 0   # Pa: cyclic stretch s(t) = stretch_stress + this · w(t/P)
//   stretch_waveform = "sine"   # sine | triangle | square (w ∈ [0, 1], from 0)
//   stretch_period_mcs = 10     # P
//   solver = "direct"           # direct | multigrid | jacobi_pcg
//   tolerance = 1e-8            # multigrid: relative residual; jacobi_pcg: ψ (1e-5 original)
//   max_iterations = 10000
//
//   [traction]                  # optional; without it the substrate carries only its
//   type = "fma"                # boundary load and is solved once before the run
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "cellmatrix/core/param_spec.hpp"
#include "cellmatrix/core/param_values.hpp"
#include "cellmatrix/scenario/scenario.hpp"
#include "cellmatrix/scenario/simulation_parts.hpp"
#include "cellmatrix/substrate/boundary_conditions.hpp"
#include "cellmatrix/substrate/substrate.hpp"

namespace cellmatrix {

const ObjectSpec& substrate_spec();

// A solver key (tolerance, max_iterations) written in the [substrate] table `table` for a
// solver that does not read it is an error, not silently ignored.
void check_solver_keys(const toml::table& table, const ParamValues& values);
// A stretch key (stretch_*) written in a [substrate] table whose boundary is not "stretch" is
// an error: it would be ignored.
void check_stretch_keys(const toml::table& table, const ParamValues& values);
// A hyperelastic key (material_stiffening_*, newton_*) the chosen material does not read is an
// error; a hyperelastic material with a viscoelastic rheology, remodelling or uniform-E
// stresses is refused (not built).
void check_material_keys(const toml::table& table, const ParamValues& values);
// The Newton solve and stiffening law of a hyperelastic `material`.
HyperelasticParams hyperelastic_params(const ParamValues& values);
// The [substrate] table of the resolved scenario: every key with its value, less the solver
// keys the chosen solver does not read, the stretch keys of a fixed border and the material
// keys the material does not read (so that the run
// folder's scenario.toml runs again).
toml::table resolved_substrate(const ParamValues& values);

// The [substrate] table's stretch protocol (boundary_conditions.hpp).
StretchProtocol stretch_protocol(const ParamValues& values);
// The [substrate] table's boundary load on `mesh` (N/m per DOF): the stretch at t = 0, or
// zero for a fixed border. build_substrate and a stretch changed between MCS use it.
std::vector<double> boundary_load_from(const ParamValues& values, const StructuredMesh& mesh);

// Builds the substrate for the lattice (fields are added to `fields`).
std::unique_ptr<Substrate> build_substrate(const ParamValues& values, const Lattice& lattice,
                                           const std::string& scenario_dir, FieldRegistry& fields);

// [substrate]'s hooks (section_registry.hpp): the substrate and its fields, before the terms
// that read them; handed to the Simulation, and solved once when no traction ever changes its
// load (a stretch, or none).
void add_substrate(const Scenario& s, SimulationParts& parts);
void attach_substrate(const Scenario& s, SimulationParts& parts, Simulation& simulation);

}  // namespace cellmatrix
