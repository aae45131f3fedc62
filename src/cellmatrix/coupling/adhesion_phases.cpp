#include "cellmatrix/coupling/adhesion_phases.hpp"

#include "cellmatrix/core/checkpoint_archive.hpp"
#include "cellmatrix/core/stream_ids.hpp"

namespace cellmatrix {

void StallForcePhase::apply(SimulationContext& context) {
  model_->compute(context.state, stall_force_);
  if (reinforcement_.strength <= 0.0 || reinforcement_.hydrostatic_stress == nullptr) return;
  const SiteField<double>& g = *reinforcement_.hydrostatic_stress;
  const Lattice& lattice = context.state.lattice();
  const int nodes_x = lattice.width() + 1;
  auto saturation = [&](int x, int y) {
    const double stress = g.at(x, y);
    return stress / (reinforcement_.stress_half_pa + stress);
  };
  for (int j = 1; j < lattice.height(); ++j) {
    for (int i = 1; i < lattice.width(); ++i) {
      Vec2& f = stall_force_[static_cast<std::size_t>(i + j * nodes_x)];
      if (f.x == 0.0 && f.y == 0.0) continue;
      const double mean = 0.25 * (saturation(i - 1, j - 1) + saturation(i, j - 1) +
                                  saturation(i - 1, j) + saturation(i, j));
      const double factor = 1.0 + reinforcement_.strength * mean;
      f = factor * f;
    }
  }
}

void StallForcePhase::save_state(CheckpointWriter& out) const {
  out.write_array(stall_force_);
}

void StallForcePhase::load_state(CheckpointReader& in) {
  in.read_array_into(std::span<Vec2>(stall_force_));
}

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
