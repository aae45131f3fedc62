// A Simulation under construction: what the sections' build hooks (section_registry.hpp) make
// before the Simulation exists, and the MCS schedule their wire hooks fill once it does.
//
// build_simulation runs, for every section the scenario has:
//   1. the build hooks, stage by stage (BuildStage), each stage in registry order: the lattice
//      makes the CPM state; the substrate, adhesions and chemical fields create the lattice
//      fields that terms read; the energy, yield and constraints fill the Hamiltonian; the
//      initialisers place the cells;
//   2. the Simulation from the state, fields and Hamiltonian;
//   3. the wire hooks, in registry order: they hand over the substrate and the adhesion model
//      and put phases into the schedule;
//   4. the phases, stage by stage (PhaseStage): one MCS is mechanics → chemistry → CPM sweep →
//      after the sweep.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <vector>

#include "cellmatrix/adhesions/focal_adhesion_model.hpp"
#include "cellmatrix/coupling/adhesion_phases.hpp"
#include "cellmatrix/coupling/simulation.hpp"
#include "cellmatrix/cpm/cpm_state.hpp"
#include "cellmatrix/cpm/terms/register_terms.hpp"
#include "cellmatrix/lattice/site_field.hpp"
#include "cellmatrix/substrate/substrate.hpp"

namespace cellmatrix {

enum class BuildStage {
  kState,         // the lattice and the cell registry
  kResources,     // substrate, adhesions, chemical fields: the fields terms read
  kHamiltonian,   // energy terms, yield, constraints
  kInitialState,  // initialisers
};
constexpr std::size_t kBuildStages = 4;

enum class PhaseStage {
  kMechanics,   // traction / stall forces, adhesion growth, solve, strains
  kChemistry,   // reaction–diffusion
  kSweep,       // the CPM sweep
  kAfterSweep,  // re-seeding nascent adhesions
};
constexpr std::size_t kPhaseStages = 4;

struct SimulationParts {
  std::optional<CpmState> state;  // set at BuildStage::kState
  std::unique_ptr<FieldRegistry> fields = std::make_unique<FieldRegistry>();
  Hamiltonian hamiltonian;
  std::unique_ptr<Substrate> substrate;  // handed to the Simulation by the substrate's wire
  std::unique_ptr<FocalAdhesionModel> adhesions;
  std::unique_ptr<AdhesionCopyListener> adhesion_listener;
  std::array<std::vector<std::unique_ptr<Operation>>, kPhaseStages> schedule;

  void add_phase(PhaseStage stage, std::unique_ptr<Operation> phase) {
    schedule[static_cast<std::size_t>(stage)].push_back(std::move(phase));
  }
  // What term and yield factories see (valid until the state moves into the Simulation).
  TermContext term_context() { return {state->lattice(), state->cells(), *fields}; }
};

}  // namespace cellmatrix
