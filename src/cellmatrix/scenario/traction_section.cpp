// [traction]'s hook (traction_section.hpp).
#include "cellmatrix/scenario/traction_section.hpp"

#include <utility>

#include "cellmatrix/coupling/adhesion_phases.hpp"
#include "cellmatrix/coupling/mechanics_phases.hpp"
#include "cellmatrix/traction/register_traction.hpp"

namespace cellmatrix {
namespace {

std::unique_ptr<TractionModel> traction_model(const Scenario& s, Simulation& simulation) {
  const TractionContext context{simulation.state().lattice(),
                                simulation.state().lattice().spacing_m(),
                                &simulation.hamiltonian()};
  return find_traction(s.traction()->type)->make(s.traction()->values, context);
}

void add_adhesion_mechanics(const Scenario& s, SimulationParts& parts, Simulation& simulation) {
  Substrate& substrate = *simulation.substrate();
  FocalAdhesionModel& model = *simulation.adhesions();
  auto& stall = simulation.own(
      std::make_unique<std::vector<Vec2>>(traction_node_count(simulation.state().lattice())));
  const double stall_reinforcement = s.adhesions()->real("stall_reinforcement");
  const StallReinforcement reinforcement{
      stall_reinforcement, s.adhesions()->real("stall_stress_half"),
      stall_reinforcement > 0.0 ? &simulation.fields().read<double>("hydrostatic_stress")
                                : nullptr};
  parts.add_phase(PhaseStage::kMechanics, std::make_unique<StallForcePhase>(
                                              traction_model(s, simulation), stall, reinforcement));
  parts.add_phase(PhaseStage::kMechanics,
                  std::make_unique<AdhesionGrowthPhase>(model, stall, substrate));
  parts.add_phase(PhaseStage::kMechanics, std::make_unique<SubstrateSolvePhase>(substrate));
  parts.add_phase(PhaseStage::kMechanics, std::make_unique<StrainPhase>(substrate));
}

}  // namespace

void add_traction_phases(const Scenario& s, SimulationParts& parts, Simulation& simulation) {
  if (simulation.adhesions()) {
    add_adhesion_mechanics(s, parts, simulation);
    return;
  }
  Substrate& substrate = *simulation.substrate();
  parts.add_phase(PhaseStage::kMechanics,
                  std::make_unique<TractionPhase>(traction_model(s, simulation), substrate));
  parts.add_phase(PhaseStage::kMechanics, std::make_unique<SubstrateSolvePhase>(substrate));
  parts.add_phase(PhaseStage::kMechanics, std::make_unique<StrainPhase>(substrate));
}

}  // namespace cellmatrix
