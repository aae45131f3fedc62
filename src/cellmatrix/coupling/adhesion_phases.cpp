#include "cellmatrix/coupling/adhesion_phases.hpp"

#include "cellmatrix/core/stream_ids.hpp"

namespace cellmatrix {

void AdhesionGrowthPhase::apply(SimulationContext& context) {
  model_.advance_mcs(context.state, stall_force_);
  const std::span<const Vec2> force = model_.force();
  std::vector<double>& load = substrate_.cell_load();
  for (std::size_t node = 0; node < force.size(); ++node) {
    load[2 * node] = force[node].x;
    load[2 * node + 1] = force[node].y;
  }
}

void AdhesionReseedPhase::apply(SimulationContext& context) {
  RandomStream random(context.seed, stream_number(StreamId::kAdhesion),
                      static_cast<std::uint64_t>(context.mcs));
  model_.reseed(context.state, random);
}

}  // namespace cellmatrix
