#include "cellmatrix/coupling/mechanics_phases.hpp"

#include "cellmatrix/core/checkpoint_archive.hpp"

namespace cellmatrix {

TractionPhase::TractionPhase(std::unique_ptr<TractionModel> model, Substrate& substrate)
    : model_(std::move(model)),
      substrate_(substrate),
      force_(static_cast<std::size_t>(substrate.problem().mesh.node_count())) {}

void TractionPhase::apply(SimulationContext& context) {
  model_->compute(context.state, force_);
  std::vector<double>& load = substrate_.cell_load();
  for (std::size_t node = 0; node < force_.size(); ++node) {
    load[2 * node] = force_[node].x;
    load[2 * node + 1] = force_[node].y;
  }
}

void TractionPhase::save_state(CheckpointWriter& out) const {
  out.write_array(force_);
}

void TractionPhase::load_state(CheckpointReader& in) {
  in.read_array_into(std::span<Vec2>(force_));
}

}  // namespace cellmatrix
